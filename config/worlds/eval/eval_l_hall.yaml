# EVALUATION ONLY (docs/performance.md, odometry): never used to choose a parameter. An L-shaped
# building of two halls joined by a 20 m opening: a long low hall (60 x 22 m, 6 m walls) with
# sparse east-west racks (3.6 m bays, 4.2 m aisles, fill 0.35-0.5: poles and beams visible) and an
# empty dock apron, and a north wing (26 x 38 m, 10 m walls) packed with north-south racks (2 m
# bays, 2.2 m aisles, fill 0.9) like a narrow-aisle store. The route drives the long hall, through
# the opening into the wing's narrow aisles and back.
name: eval_l_hall
seed: 41
pallet: {along_m: 0.8, depth_m: 1.2, height_m: 1.2}
halls:
  - name: long_hall
    min_m: [0, 0]
    max_m: [60, 22]
    wall_height_m: 6
    doors:
      - {wall: north, center_m: 47, width_m: 20}
      - {wall: south, center_m: 10, width_m: 5}
  - name: wing
    min_m: [34, 22]
    max_m: [60, 60]
    wall_height_m: 10
    doors:
      - {wall: south, center_m: 13, width_m: 20}
racks:
  # Long hall: a single rack on the south wall and two double lanes, sparse.
  - {name: L1, origin_m: [18, 1.0], bays: 10, pole_spacing_m: 3.6, kind: single, open_side: left, height_m: 4.5,
     beam_levels_m: [1.5, 3.0], fill_ratio: 0.4}
  - {name: L2, origin_m: [18, 7.2], bays: 10, pole_spacing_m: 3.6, height_m: 4.5, beam_levels_m: [1.5, 3.0],
     fill_ratio: 0.35}
  - {name: L3, origin_m: [18, 14.1], bays: 10, pole_spacing_m: 3.6, height_m: 4.5, beam_levels_m: [1.5, 3.0],
     fill_ratio: 0.5}
  # Wing: narrow-aisle north-south lanes (x centres 2.2 m + 2.7 m apart), y 30 .. 56, full.
  - {name: W1, origin_m: [37.5, 30], yaw_deg: 90, bays: 13, pole_spacing_m: 2.0, height_m: 8,
     beam_levels_m: [1.6, 3.2, 4.8, 6.4], fill_ratio: 0.9}
  - {name: W2, origin_m: [42.4, 30], yaw_deg: 90, bays: 13, pole_spacing_m: 2.0, height_m: 8,
     beam_levels_m: [1.6, 3.2, 4.8, 6.4], fill_ratio: 0.9}
  - {name: W3, origin_m: [47.3, 30], yaw_deg: 90, bays: 13, pole_spacing_m: 2.0, height_m: 8,
     beam_levels_m: [1.6, 3.2, 4.8, 6.4], fill_ratio: 0.85}
  - {name: W4, origin_m: [52.2, 30], yaw_deg: 90, bays: 13, pole_spacing_m: 2.0, height_m: 8,
     beam_levels_m: [1.6, 3.2, 4.8, 6.4], fill_ratio: 0.9}
structures:
  # Dock apron at the long hall's west end: a few pallets and a parked truck outside the door.
  - {kind: floor_pallet, center_m: [6, 8], size_m: [1.2, 0.8, 1.3]}
  - {kind: floor_pallet, center_m: [6, 13], size_m: [2.4, 1.6, 1.3]}
  - {kind: clutter, center_m: [12, 21], size_m: [2.0, 0.8, 0.9]}
  - {kind: pole_like, center_m: [30, 11], size_m: [0.4, 0.4, 6]}
regions:
  - {name: long_hall, min_m: [0, 0], max_m: [60, 22]}
  - {name: wing, min_m: [34, 22], max_m: [60, 60]}
# Long hall aisles at y 3.7 (between L1 and L2) and 10.65, west to the apron, then north into the
# wing, its narrow aisles at x 39.95 and 49.75 (up and down), back out and east along y 19.
route_m: [56, 3.7, 14, 3.7, 14, 10.65, 56, 10.65, 56, 17.5, 3, 17.5, 3, 4, 8, 2.5, 8, 19.5, 39.95, 19.5,
          39.95, 27.5, 39.95, 57.5, 44.85, 57.5, 44.85, 28, 49.75, 28, 49.75, 57.5, 57.5, 57.5, 57.5, 24]
people:
  count: 4
  flows:
    - {path_m: [5, 17.5, 55, 17.5], weight: 2}
    - {path_m: [47, 20, 47, 28], weight: 2}
    - {path_m: [57.5, 26, 57.5, 57], weight: 1}
