# Modelled on the seed's Coop warehouse (§3.2): large and regular. Nine lanes of racks, poles 2 m
# apart, aisles just over 2 m (2.3 m), many poles hidden behind stored goods (high fill ratios;
# goods stand a little proud of the aisle face).
#
# Slot count: 2 slots per bay and side (floor((2.0 - 0.1) / 0.8)); two single lanes of 26 bays
# against the south and north walls (52 each) and seven double lanes of 16 bays (64 each):
# 52 + 7 x 64 + 52 = 552, the seed's "554 counted in the map" within one bay.
name: coop_like
seed: 11
pallet: {along_m: 0.8, depth_m: 1.2, height_m: 1.2}
halls:
  - name: hall
    min_m: [0, 0]
    max_m: [70, 40.5]
    wall_height_m: 10
    doors:
      - {wall: east, center_m: 20, width_m: 5}
racks:
  - {name: L1, origin_m: [5, 1.0], bays: 26, kind: single, open_side: left, pole_spacing_m: 2.0, height_m: 7,
     beam_levels_m: [1.5, 3.0, 4.5, 6.0], fill_ratio: 0.85, floor_fill_ratio: 0.7}
  - {name: L2, origin_m: [10, 5.275], bays: 16, pole_spacing_m: 2.0, height_m: 7, beam_levels_m: [1.5, 3.0, 4.5, 6.0],
     fill_ratio: 0.85, floor_fill_ratio: 0.7}
  - {name: L3, origin_m: [10, 10.275], bays: 16, pole_spacing_m: 2.0, height_m: 7, beam_levels_m: [1.5, 3.0, 4.5, 6.0],
     fill_ratio: 0.9, floor_fill_ratio: 0.7}
  - {name: L4, origin_m: [10, 15.275], bays: 16, pole_spacing_m: 2.0, height_m: 7, beam_levels_m: [1.5, 3.0, 4.5, 6.0],
     fill_ratio: 0.8, floor_fill_ratio: 0.6}
  - {name: L5, origin_m: [10, 20.275], bays: 16, pole_spacing_m: 2.0, height_m: 7, beam_levels_m: [1.5, 3.0, 4.5, 6.0],
     fill_ratio: 0.9, floor_fill_ratio: 0.8}
  - {name: L6, origin_m: [10, 25.275], bays: 16, pole_spacing_m: 2.0, height_m: 7, beam_levels_m: [1.5, 3.0, 4.5, 6.0],
     fill_ratio: 0.85, floor_fill_ratio: 0.7}
  - {name: L7, origin_m: [10, 30.275], bays: 16, pole_spacing_m: 2.0, height_m: 7, beam_levels_m: [1.5, 3.0, 4.5, 6.0],
     fill_ratio: 0.8, floor_fill_ratio: 0.7}
  - {name: L8, origin_m: [10, 35.275], bays: 16, pole_spacing_m: 2.0, height_m: 7, beam_levels_m: [1.5, 3.0, 4.5, 6.0],
     fill_ratio: 0.9, floor_fill_ratio: 0.7}
  - {name: L9, origin_m: [5, 39.55], bays: 26, kind: single, open_side: right, pole_spacing_m: 2.0, height_m: 7,
     beam_levels_m: [1.5, 3.0, 4.5, 6.0], fill_ratio: 0.85, floor_fill_ratio: 0.7}
structures:
  - {kind: pole_like, center_m: [64, 10], size_m: [0.5, 0.5, 10]}   # building columns in the goods-in area
  - {kind: pole_like, center_m: [64, 20], size_m: [0.5, 0.5, 10]}
  - {kind: pole_like, center_m: [64, 30], size_m: [0.5, 0.5, 10]}
  - {kind: floor_pallet, center_m: [66, 12], size_m: [1.2, 0.8, 1.5]}
  - {kind: floor_pallet, center_m: [66, 13.5], size_m: [1.2, 0.8, 1.5]}
  - {kind: floor_pallet, center_m: [66, 26], size_m: [1.2, 0.8, 1.0]}
  - {kind: truck, center_m: [52, 24], size_m: [2.5, 1.0, 1.2]}        # a parked order picker
regions:
  - {name: racks, min_m: [0, 0], max_m: [60, 40.5]}
  - {name: goods_in, min_m: [60, 0], max_m: [70, 40.5]}
route_m: [3, 2.775, 59, 2.775, 59, 7.775, 7, 7.775, 7, 12.775, 45, 12.775, 45, 17.775, 7, 17.775, 7, 22.775,
          45, 22.775, 45, 27.775, 7, 27.775, 7, 32.775, 59, 32.775, 59, 37.775, 3, 37.775]
people:
  count: 8
  speed_mps: 1.2
  flows:
    - {path_m: [45, 3, 45, 37], weight: 4}    # the main cross aisle by goods-in
    - {path_m: [7, 3, 7, 37], weight: 2}      # the back cross aisle
    - {path_m: [45, 20, 68, 20], weight: 2}   # to the door
    - {path_m: [10, 22.775, 40, 22.775], weight: 1}   # picking in one aisle
