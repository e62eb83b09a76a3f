# Site profile: Coop (seed §3.2), a large, regular warehouse of double racks and 2.3 m aisles.
# The seed's parameters: w_a 2.2 m, r 0.35 m, m 5, t_l 0.75 (loose).
# Keys: docs/configuration.md, "Site profiles".
name: coop
pallet: {along_m: 0.8, depth_m: 1.2}   # EUR pallet, long side into the rack
aisle_width_m: 2.2                     # w_a
radius_m: 0.35                         # r
min_pole_points: 5                     # m
line_threshold: 0.75                   # t_l on λ2/λ3
min_pole_height_m: 1.0                 # goods stand proud of the faces: poles are seen through
                                       # 0.15 m gaps from across a 2.3 m aisle, over short spans
