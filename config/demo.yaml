# The README's main job: one simulated robot drives through the coop_like warehouse
# (config/worlds/coop_like.yaml) and a recorder writes what it publishes to output/demo/:
# lidar scans, wheel odometry, people detections and the ground-truth trajectory.
# Everything stays on this machine (shared memory and UDP on 127.0.0.1).
dds:
  domain_id: 0            # $SEMMAP_DOMAIN_ID overrides
  profile: semmap_local

launch:
  run_until_done: [robot1/sim]   # the run ends once the robot has driven its stretch
  linger_s: 1.0                  # time for the recorder to write the last samples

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
          wait_for_readers: 1     # the recorder, so no scan is lost at start-up
          simulation:
            duration_s: 20        # 200 scans at 10 Hz along the first aisle
      - name: recorder
        type: recorder
        params:
          out_dir: ../output/demo
          topics:
            - {topic: semmap/scans, qos: lossless}
            - {topic: semmap/wheel_odometry}
            - {topic: semmap/people}
            - {topic: semmap/ground_truth}
