# One robot's pipeline, for a robot that runs apart from the fleet server (config/fleet_server.yaml):
# the simulated robot1 in the coop_like warehouse (sim robot_index 0), its lidar odometry and pose
# graph, publishing semmap/keyframes, semmap/poses, semmap/map_cloud and semmap/people under its
# robot id. The launcher has no option to override the robot id: for robot2 copy this file and
# set id: robot2 and robot_index: 1 (robot k drives the route forwards for even k, backwards for
# odd k). Start the fleet server first: keyframes are not kept for late joiners (lossless,
# VOLATILE), so the odometry waits for the fleet's readers (below) up to 30 s.
# Several hosts: use the semmap_network profile with peers/interfaces (docs/dds.md) and run the
# odometry in the launcher's process (drop `process: own`: an own-process component with
# semmap_network did not receive scans in the multi-host test setup, docs/dds.md "Known limits");
# this file keeps everything on this machine.
dds:
  domain_id: 0            # $SEMMAP_DOMAIN_ID overrides
  profile: semmap_local

launch:
  run_until_done: [robot1/sim]
  linger_s: 3.0

robots:
  - id: robot1
    components:
      - name: sim
        type: sim
        params:
          world: worlds/coop_like.yaml
          robot_index: 0
          real_time_factor: 2
          qos: lossless
          wait_for_readers: 2     # its odometry and the fleet's places (which reads semmap/scans)
          simulation:
            duration_s: 40
            lidar: {azimuth_step_deg: 0.4}
      - name: odometry
        type: odometry
        process: own
        params:
          # its pose graph, the fleet server's fleet_map and occupancy; add one per other robot's
          # pose graph on the same domain (DDS matches every reader of the topic)
          wait_for_keyframe_readers: 3
      - name: pose_graph
        type: pose_graph
        params:
          out_dir: ../output/robot/map
