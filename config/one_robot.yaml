# One robot, the whole pipeline in one launcher (the demo before the fleet): one simulated robot drives through the coop_like warehouse
# (config/worlds/coop_like.yaml); its lidar odometry and pose graph map it (output/one_robot/map/:
# keyframes.tum, keyframes/, graph.g2o, map.pcd), the occupancy component raytraces the keyframes
# into the 2D navigation map (output/one_robot/occupancy/: occupancy.yaml + .pgm, occupancy.png), the
# shelves component finds racks and pick-slots in the map cloud (output/one_robot/shelves/: slots.json
# + .geojson, overlay.png), the declutter component removes clutter from the 2D map by ROSE
# (output/one_robot/declutter/), the flow component turns the people detections into a CLiFF-map
# (output/one_robot/flow/: cliff.csv, flow.png), the storage component suggests temporary pallet
# storage from those and the pick-slots (output/one_robot/storage/), the places component groups the
# scans into place categories (output/one_robot/places/: places.json, dendrogram.png), and a recorder writes what is
# published to output/one_robot/: lidar scans, wheel odometry, people detections, the ground-truth
# trajectory, the lidar odometry, the optimised poses, the map cloud, the occupancy grid, the
# pick-slots, the decluttered grid, the flow map, the storage regions and the place categories.
# Everything stays on this machine (shared memory and UDP on 127.0.0.1).
dds:
  domain_id: 0            # $SEMMAP_DOMAIN_ID overrides
  profile: semmap_local

launch:
  run_until_done: [robot1/sim]   # the run ends once the robot has driven its stretch
  linger_s: 2.0                  # time for odometry, pose graph and recorder to finish the last scans

robots:
  - id: robot1
    components:
      - name: sim
        type: sim
        params:
          world: worlds/coop_like.yaml
          robot_index: 0
          real_time_factor: 4     # 4x faster than real time
          qos: lossless
          wait_for_readers: 3     # the recorder, the odometry and places, so no scan is lost at start-up
          simulation:
            duration_s: 20        # 200 scans at 10 Hz along the first aisle
      - name: odometry
        type: odometry
        process: own          # its own process: registration does not compete with the simulator's thread
        params:
          wait_for_keyframe_readers: 2   # pose graph and occupancy: keyframes are not kept for late joiners
      - name: pose_graph
        type: pose_graph
        params:
          out_dir: ../output/one_robot/map
      - name: shelves
        type: shelves
        params:
          site: sites/coop.yaml   # the profile of the coop_like world's warehouse
          out_dir: ../output/one_robot/shelves
      - name: occupancy
        type: occupancy
        params:
          out_dir: ../output/one_robot/occupancy
      - name: declutter
        type: declutter
        params:
          period_s: 2              # the grid changes every keyframe; ROSE takes ~0.1 s
          out_dir: ../output/one_robot/declutter
      - name: flow
        type: flow
        params:
          period_s: 2
          out_dir: ../output/one_robot/flow
      - name: storage
        type: storage
        params:
          period_s: 2
          out_dir: ../output/one_robot/storage
      - name: places
        type: places
        params:
          scan_every: 5
          period_s: 2
          out_dir: ../output/one_robot/places
      - name: recorder
        type: recorder
        params:
          out_dir: ../output/one_robot
          replace_previous: true   # a rerun replaces this recorder's earlier recording
          topics:
            - {topic: semmap/scans, qos: lossless}
            - {topic: semmap/wheel_odometry}
            - {topic: semmap/people}
            - {topic: semmap/ground_truth}
            - {topic: semmap/odometry}
            - {topic: semmap/poses}
            - {topic: semmap/map_cloud}
            - {topic: semmap/occupancy}
            - {topic: semmap/pick_slots}
            - {topic: semmap/decluttered}
            - {topic: semmap/flow}
            - {topic: semmap/storage}
            - {topic: semmap/places}
      - name: report                          # last: it stops after the others published their final layers
        type: report
        params:
          out_dir: ../output/one_robot/report          # every layer's image and summary.json in one folder
          truth_world: worlds/coop_like.yaml      # scores against the simulator's truth
          align_to_ground_truth: true             # the robot's map frame is its first keyframe's pose
