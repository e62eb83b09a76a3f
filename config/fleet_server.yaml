# The fleet server alone: the robot "fleet" merging robots that run elsewhere (config/robot.yaml,
# one launcher per robot) and the semantic layers of the merged map, published RELIABLE +
# TRANSIENT_LOCAL under robot_id "fleet" for a fleet manager (docs/fleet.md). The frames are the
# coop_like simulation's: robot1 (robot_index 0) starts at (3, 2.775), robot2 (robot_index 1) at
# (3, 37.775), both heading +x; a robot listed here that never runs is reported in the status.
dds:
  domain_id: 0            # $SEMMAP_DOMAIN_ID overrides
  profile: semmap_local

robots:
  - id: fleet
    components:
      - name: fleet_map
        type: fleet_map
        params:
          robots:
            - {id: robot1, T_fleet_robotmap: {x_m: 3, y_m: 2.775, z_m: 1.2, yaw_deg: 0}, people_frame: fleet}
            - {id: robot2, T_fleet_robotmap: {x_m: 3, y_m: 37.775, z_m: 1.2, yaw_deg: 0}, people_frame: fleet}
          map_period_s: 4
          wait_for_keyframe_readers: 2   # its own keyframe reader and the fleet's occupancy (robots' pose graphs count too)
          out_dir: ../output/fleet_server/map
      - name: occupancy
        type: occupancy
        params:
          out_dir: ../output/fleet_server/occupancy
      - name: shelves
        type: shelves
        params:
          site: sites/coop.yaml
          out_dir: ../output/fleet_server/shelves
      - name: declutter
        type: declutter
        params:
          period_s: 2
          out_dir: ../output/fleet_server/declutter
      - name: flow
        type: flow
        params:
          period_s: 4
          out_dir: ../output/fleet_server/flow
      - name: storage
        type: storage
        params:
          period_s: 2
          out_dir: ../output/fleet_server/storage
      - name: places
        type: places
        params:
          scan_every: 1
          period_s: 5
          out_dir: ../output/fleet_server/places
      - name: recorder
        type: recorder
        params:
          out_dir: ../output/fleet_server
          replace_previous: true   # a rerun replaces this recorder's earlier recording
          all_robots: true
          topics:
            - {topic: semmap/ground_truth}
            - {topic: semmap/poses}
            - {topic: semmap/occupancy}
            - {topic: semmap/pick_slots}
            - {topic: semmap/decluttered}
            - {topic: semmap/flow}
            - {topic: semmap/storage}
            - {topic: semmap/places}
