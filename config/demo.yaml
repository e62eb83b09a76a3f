# The README's main job: two simulated robots map the coop_like warehouse together
# (config/worlds/coop_like.yaml) and the fleet map merges them. robot1 (sim robot_index 0) drives
# the route forwards from (3, 2.775), robot2 (robot_index 1) backwards from (3, 37.775); each runs
# its own lidar odometry and pose graph under its robot id. The robot "fleet" merges both
# (fleet_map: keyframes, poses, the map cloud and people in the fleet frame, here the simulator's
# world frame) and runs the semantic components on that instance: occupancy (the 2D navigation
# map), shelves (racks and pick-slots), declutter (ROSE), flow (CLiFF-map of the people), storage
# (temporary pallet storage) and places (place categories). A fleet manager reads their topics
# with robot_id "fleet" (docs/fleet.md). Last, the report component reads those layers as a fleet
# manager would, prints a summary of every layer with its scores against the simulator's truth and
# writes every layer's image and summary.json to output/demo/report/. Each component's own files
# are in output/demo/<layer>/; a recorder writes the fleet's layers and the robots' ground truth to
# output/demo/<robot_id>/. Everything stays on this machine (shared memory and UDP on 127.0.0.1).
dds:
  domain_id: 0            # $SEMMAP_DOMAIN_ID overrides
  profile: semmap_local

launch:
  run_until_done: [robot1/sim, robot2/sim]   # the run ends once both robots have driven their stretch
  linger_s: 3.0                              # time for odometry, pose graphs and the fleet to finish

robots:
  - id: robot1
    components:
      - name: sim
        type: sim
        params:
          world: worlds/coop_like.yaml
          robot_index: 0          # forwards along the route
          real_time_factor: 2
          qos: lossless
          wait_for_readers: 3     # both robots' odometry and the fleet's places see every scan topic reader
          simulation:
            duration_s: 40
            lidar: {azimuth_step_deg: 0.4}
      - name: odometry
        type: odometry
        process: own
        params:
          wait_for_keyframe_readers: 4   # both pose graphs, the fleet map and the fleet's occupancy
      - name: pose_graph
        type: pose_graph
        params:
          out_dir: ../output/demo/robot1_map
  - id: robot2
    components:
      - name: sim
        type: sim
        params:
          world: worlds/coop_like.yaml
          robot_index: 1          # backwards along the route
          real_time_factor: 2
          qos: lossless
          wait_for_readers: 3
          simulation:
            duration_s: 40
            lidar: {azimuth_step_deg: 0.4}
      - name: odometry
        type: odometry
        process: own
        params:
          wait_for_keyframe_readers: 4
      - name: pose_graph
        type: pose_graph
        params:
          out_dir: ../output/demo/robot2_map
  - id: fleet
    components:
      - name: fleet_map
        type: fleet_map
        params:
          robots:
            # T_fleet_robotmap: a robot's map frame is its first keyframe's sensor pose, i.e. its
            # start on the route at the lidar's 1.2 m; both start heading +x.
            - {id: robot1, T_fleet_robotmap: {x_m: 3, y_m: 2.775, z_m: 1.2, yaw_deg: 0}, people_frame: fleet}
            - {id: robot2, T_fleet_robotmap: {x_m: 3, y_m: 37.775, z_m: 1.2, yaw_deg: 0}, people_frame: fleet}
          map_period_s: 4
          wait_for_keyframe_readers: 4   # its own keyframe reader, the fleet's occupancy and the two pose graphs (which drop them)
          out_dir: ../output/demo/map
      - name: occupancy
        type: occupancy
        params:
          out_dir: ../output/demo/occupancy
      - name: shelves
        type: shelves
        params:
          site: sites/coop.yaml
          out_dir: ../output/demo/shelves
      - name: declutter
        type: declutter
        params:
          period_s: 2
          out_dir: ../output/demo/declutter
      - name: flow
        type: flow
        params:
          period_s: 4
          out_dir: ../output/demo/flow
      - name: storage
        type: storage
        params:
          period_s: 2
          out_dir: ../output/demo/storage
      - name: places
        type: places
        params:
          scan_every: 1           # the fleet's scans are its keyframes' clouds, about one per metre
          period_s: 5
          out_dir: ../output/demo/places
      - name: recorder
        type: recorder
        params:
          out_dir: ../output/demo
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
      - name: report                # last: it stops after the others published their final layers
        type: report
        params:
          out_dir: ../output/demo/report
          truth_world: worlds/coop_like.yaml   # scores against the simulator's truth (the fleet frame is its world frame)
