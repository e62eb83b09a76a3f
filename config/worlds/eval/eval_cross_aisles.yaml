# EVALUATION ONLY (docs/performance.md, odometry): never used to choose a parameter. A tall hall
# whose south block of racks runs north-south (six double lanes, 2.4 m bays, 3 m aisles) and whose
# north block runs east-west (three double lanes, 3.3 m bays, 3.6 m aisles), a long single rack on
# the east wall, an open cross-dock strip with block-stacked pallets between the blocks. The route
# serpentines through the north-south aisles, crosses the open strip on a diagonal, and drives the
# east-west aisles: turns of 90 and 135 deg, one leg along the wall-side single rack.
name: eval_cross_aisles
seed: 23
pallet: {along_m: 0.8, depth_m: 1.2, height_m: 1.2}
halls:
  - name: hall
    min_m: [0, 0]
    max_m: [48, 60]
    wall_height_m: 9
    doors:
      - {wall: west, center_m: 30, width_m: 4}
      - {wall: north, center_m: 40, width_m: 6}
racks:
  # South block: north-south lanes (yaw 90 deg), x centres 3 m + 2.7 m apart, y 3 .. 22.2.
  - {name: S1, origin_m: [6.0, 3], yaw_deg: 90, bays: 8, pole_spacing_m: 2.4, fill_ratio: 0.75}
  - {name: S2, origin_m: [11.7, 3], yaw_deg: 90, bays: 8, pole_spacing_m: 2.4, fill_ratio: 0.6}
  - {name: S3, origin_m: [17.4, 3], yaw_deg: 90, bays: 8, pole_spacing_m: 2.4, fill_ratio: 0.85}
  - {name: S4, origin_m: [23.1, 3], yaw_deg: 90, bays: 8, pole_spacing_m: 2.4, fill_ratio: 0.7}
  - {name: S5, origin_m: [28.8, 3], yaw_deg: 90, bays: 8, pole_spacing_m: 2.4, fill_ratio: 0.5}
  - {name: S6, origin_m: [34.5, 3], yaw_deg: 90, bays: 8, pole_spacing_m: 2.4, fill_ratio: 0.8}
  # East wall: a single rack open to the west, the whole height of the hall.
  - {name: E1, origin_m: [46.9, 3], yaw_deg: 90, bays: 16, pole_spacing_m: 3.3, kind: single, open_side: left,
     fill_ratio: 0.65}
  # North block: east-west lanes, y centres 3.6 m + 2.7 m apart, x 4 .. 36.
  - {name: N1, origin_m: [4, 38], bays: 8, pole_spacing_m: 3.3, height_m: 7.5, beam_levels_m: [1.8, 3.6, 5.4],
     fill_ratio: 0.7}
  - {name: N2, origin_m: [4, 44.3], bays: 8, pole_spacing_m: 3.3, height_m: 7.5, beam_levels_m: [1.8, 3.6, 5.4],
     fill_ratio: 0.55}
  - {name: N3, origin_m: [4, 50.6], bays: 8, pole_spacing_m: 3.3, height_m: 7.5, beam_levels_m: [1.8, 3.6, 5.4],
     fill_ratio: 0.8}
structures:
  # Cross-dock strip: block stacks and loose pallets, building columns.
  - {kind: floor_pallet, center_m: [10, 29], size_m: [4.8, 2.4, 2.4]}
  - {kind: floor_pallet, center_m: [22, 27.5], size_m: [3.6, 2.4, 1.2]}
  - {kind: floor_pallet, center_m: [31, 30], size_m: [2.4, 3.6, 3.6]}
  - {kind: floor_pallet, center_m: [38, 26.5], size_m: [1.2, 0.8, 1.3]}
  - {kind: pole_like, center_m: [16, 32.5], size_m: [0.5, 0.5, 9]}
  - {kind: pole_like, center_m: [32, 33.5], size_m: [0.5, 0.5, 9]}
  - {kind: clutter, center_m: [41, 33], size_m: [1.5, 1.0, 1.1]}
regions:
  - {name: south_block, min_m: [0, 0], max_m: [48, 24]}
  - {name: cross_dock, min_m: [0, 24], max_m: [48, 36]}
  - {name: north_block, min_m: [0, 36], max_m: [48, 60]}
# Aisles of the south block at x = 8.85, 14.55, 20.25, 25.95, 31.65; then east along y 24.5, a
# diagonal across the strip, the north block's aisles at y 41.15 and 47.45, back down the east aisle.
route_m: [2.5, 1.5, 8.85, 1.5, 8.85, 23.0, 14.55, 23.0, 14.55, 1.8, 20.25, 1.8, 20.25, 23.0, 25.95, 23.0,
          25.95, 1.8, 31.65, 1.8, 31.65, 24.5, 40, 24.5, 42.5, 24.5, 34, 34.5, 2.5, 34.5, 2.5, 41.15, 37.5, 41.15,
          37.5, 47.45, 2.5, 47.45, 2.5, 56, 42, 56, 42, 26, 44, 6]
people:
  count: 5
  flows:
    - {path_m: [3, 30, 45, 30], weight: 3}
    - {path_m: [40, 58, 40, 4], weight: 2}
    - {path_m: [3, 41, 36, 41], weight: 1}
