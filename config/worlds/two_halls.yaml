# Two connected halls that look different (seed §6): hall A with racks, hall B with free-floor
# storage (blocks of stacked pallets), joined by a door in the shared wall.
name: two_halls
seed: 5
pallet: {along_m: 0.8, depth_m: 1.2, height_m: 1.2}
halls:
  - name: hall_a
    min_m: [0, 0]
    max_m: [40, 30]
    wall_height_m: 8
    doors:
      - {wall: east, center_m: 15, width_m: 5}
  - name: hall_b
    min_m: [40, 0]
    max_m: [80, 30]
    wall_height_m: 6
    doors:
      - {wall: west, center_m: 15, width_m: 5}
racks:
  - {name: A1, origin_m: [6, 4.5], bays: 10, pole_spacing_m: 2.7, fill_ratio: 0.7}
  - {name: A2, origin_m: [6, 10.5], bays: 10, pole_spacing_m: 2.7, fill_ratio: 0.6}
  - {name: A3, origin_m: [6, 19.5], bays: 10, pole_spacing_m: 2.7, fill_ratio: 0.7}
  - {name: A4, origin_m: [6, 25.5], bays: 10, pole_spacing_m: 2.7, fill_ratio: 0.8}
structures:
  # Hall B: block stacks of pallets on the floor, in rows with lanes between them.
  - {kind: floor_pallet, center_m: [50, 5], size_m: [6, 3.6, 2.4]}
  - {kind: floor_pallet, center_m: [60, 5], size_m: [6, 3.6, 3.6]}
  - {kind: floor_pallet, center_m: [70, 5], size_m: [6, 3.6, 1.2]}
  - {kind: floor_pallet, center_m: [50, 25], size_m: [6, 3.6, 3.6]}
  - {kind: floor_pallet, center_m: [60, 25], size_m: [6, 3.6, 2.4]}
  - {kind: floor_pallet, center_m: [70, 25], size_m: [6, 3.6, 2.4]}
  - {kind: floor_pallet, center_m: [55, 15], size_m: [3.6, 4.8, 1.2]}
  - {kind: floor_pallet, center_m: [68, 15], size_m: [3.6, 4.8, 2.4]}
  - {kind: pole_like, center_m: [62, 12.5], size_m: [0.4, 0.4, 6]}   # building columns, clear of the route
  - {kind: pole_like, center_m: [62, 17.5], size_m: [0.4, 0.4, 6]}
regions:
  - {name: hall_a, min_m: [0, 0], max_m: [40, 30]}
  - {name: hall_b, min_m: [40, 0], max_m: [80, 30]}
# Every rack from both sides: the five aisles (y 1.6, 7.5, 15, 22.5, 28), then through the door.
route_m: [3, 1.6, 36, 1.6, 36, 7.5, 3, 7.5, 3, 22.5, 36, 22.5, 36, 28, 3, 28, 3, 15, 46, 15, 46, 10, 75, 10, 75, 20,
          46, 20, 46, 15.5]
people:
  count: 5
  flows:
    - {path_m: [20, 15, 62, 15], weight: 3}   # through the door
    - {path_m: [45, 2, 45, 28], weight: 1}
    - {path_m: [3, 3, 3, 27], weight: 1}
