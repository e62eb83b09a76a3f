# The README's main job: one robot plays the built-in synthetic room (until the warehouse simulator
# lands) and a recorder writes what it receives to output/demo/. Everything stays on this machine.
dds:
  domain_id: 0            # $SEMMAP_DOMAIN_ID overrides
  profile: semmap_local   # shared memory + UDP on 127.0.0.1 only

launch:
  run_until_done: [robot1/player]   # the run ends once the player has played its sequence
  linger_s: 1.0                     # time for the recorder to write the last scans

robots:
  - id: robot1
    components:
      - name: player
        type: player
        params:
          source: synthetic
          rate_hz: 10
          wait_for_readers: 1      # the recorder, so no scan is lost at start-up
          qos: lossless
          synthetic:
            scan_count: 40
      - name: recorder
        type: recorder
        params:
          out_dir: ../output/demo
          topics:
            - topic: semmap/scans
              qos: lossless
            - topic: semmap/ground_truth
