# Modelled on the seed's Orkla Foods warehouse (§3.2): smaller and less structured. Five lanes of
# racks with poles 3 m apart and aisles of 2 to 4 m (105 production pick-slots), one further rack
# of 10 slots not used in production, pole-like structure right next to two racks (where the seed's
# false positives came from), an open marshalling area, conveyors and a wrapping machine.
#
# Slot count: 3 slots per bay and side (floor((3.0 - 0.1) / 0.8)); lanes A (single, 5 bays) 15,
# B (double, 5) 30, C (double, 4) 24, D (double, 4) 24, E (single, 4) 12 = 105; F (single,
# 1.8 m spacing, 2 slots per bay, 5 bays) 10, not in production.
name: orkla_like
seed: 7
pallet: {along_m: 0.8, depth_m: 1.2, height_m: 1.2}
halls:
  - name: hall
    min_m: [0, 0]
    max_m: [70, 46]
    wall_height_m: 8
    doors:
      - {wall: south, center_m: 45, width_m: 6}
      - {wall: east, center_m: 20, width_m: 5}
racks:
  - {name: A, origin_m: [5, 1.0], bays: 5, kind: single, open_side: left, fill_ratio: 0.6}
  - {name: B, origin_m: [5, 5.975], bays: 5, kind: double, fill_ratio: 0.7}
  - {name: C, origin_m: [5, 10.675], bays: 4, kind: double, fill_ratio: 0.5}
  - {name: D, origin_m: [5, 17.375], bays: 4, kind: double, fill_ratio: 0.7}
  - {name: E, origin_m: [5, 21.85], bays: 4, kind: single, open_side: right, fill_ratio: 0.6}
  - {name: F, origin_m: [55, 44.2], bays: 5, kind: single, open_side: right, pole_spacing_m: 1.8,
     height_m: 4, beam_levels_m: [1.5, 3.0], in_production: false, fill_ratio: 0.4}
structures:
  # Pole-like structure right beside racks B and D, and a sign post by rack A.
  - {kind: pole_like, center_m: [20.7, 6.4], size_m: [0.4, 0.4, 8]}      # building column at B's end
  - {kind: pole_like, center_m: [17.6, 16.6], size_m: [0.12, 0.12, 2.2]}  # machine legs beside D
  - {kind: pole_like, center_m: [17.6, 18.1], size_m: [0.12, 0.12, 2.2]}
  - {kind: clutter, center_m: [18.6, 17.35], size_m: [1.6, 2.0, 1.5], z_min_m: 0.6}  # the machine on them
  - {kind: pole_like, center_m: [20.5, 2.2], size_m: [0.08, 0.08, 2.5]}   # sign post by A
  - {kind: wall, center_m: [13, 22.75], size_m: [17, 0.25, 5]}           # the wall behind single rack E
  # Conveyors from the factory: belts on legs.
  - {kind: conveyor, center_m: [35, 30], size_m: [20, 1.0, 0.3], z_min_m: 0.8}
  - {kind: pole_like, center_m: [26, 29.6], size_m: [0.08, 0.08, 0.8]}
  - {kind: pole_like, center_m: [26, 30.4], size_m: [0.08, 0.08, 0.8]}
  - {kind: pole_like, center_m: [32, 29.6], size_m: [0.08, 0.08, 0.8]}
  - {kind: pole_like, center_m: [32, 30.4], size_m: [0.08, 0.08, 0.8]}
  - {kind: pole_like, center_m: [38, 29.6], size_m: [0.08, 0.08, 0.8]}
  - {kind: pole_like, center_m: [38, 30.4], size_m: [0.08, 0.08, 0.8]}
  - {kind: pole_like, center_m: [44, 29.6], size_m: [0.08, 0.08, 0.8]}
  - {kind: pole_like, center_m: [44, 30.4], size_m: [0.08, 0.08, 0.8]}
  # The pallet wrapper: a turntable and its mast.
  - {kind: wrapper, center_m: [50, 30], size_m: [2.2, 2.2, 0.3]}
  - {kind: pole_like, center_m: [51.5, 31.5], size_m: [0.2, 0.2, 3.0]}
  # Marshalling lanes: pallets waiting for shipping, and a parked truck.
  - {kind: floor_pallet, center_m: [40, 8], size_m: [1.2, 0.8, 1.3]}
  - {kind: floor_pallet, center_m: [41.5, 8], size_m: [1.2, 0.8, 1.3]}
  - {kind: floor_pallet, center_m: [43, 8], size_m: [1.2, 0.8, 1.3]}
  - {kind: floor_pallet, center_m: [40, 12], size_m: [1.2, 0.8, 1.3]}
  - {kind: floor_pallet, center_m: [41.5, 12], size_m: [1.2, 0.8, 1.3]}
  - {kind: truck, center_m: [62, 8], size_m: [2.0, 6.0, 2.5]}
regions:
  - {name: racks, min_m: [0, 0], max_m: [24, 24]}
  - {name: marshalling, min_m: [24, 0], max_m: [70, 46]}
  - {name: north, min_m: [0, 24], max_m: [24, 46]}
route_m: [2.5, 3.125, 22.5, 3.125, 22.5, 8.325, 2.5, 8.325, 2.5, 14.025, 23.5, 14.025, 23.5, 19.975,
          2.5, 19.975, 2.5, 25, 40, 25, 40, 16, 60, 16, 60, 42.3, 66, 42.3]
people:
  count: 6
  speed_mps: 1.2
  flows:
    - {path_m: [3, 26, 45, 26, 45, 4], weight: 3}     # the main corridor to the marshalling door
    - {path_m: [25, 3, 25, 22], weight: 2}            # across the rack ends
    - {path_m: [30, 40, 65, 40], weight: 1}
    - {path_m: [2.5, 5, 2.5, 20], weight: 1}          # the west ends of the aisles (quiet)
