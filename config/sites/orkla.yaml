# Site profile: Orkla Foods (seed §3.2), a smaller and less structured warehouse with racks in
# lanes and aisles of 2 to 4 m. The seed's parameters: w_a 4.5 m, r 0.35 m, m 5, t_l 0.25 (strict;
# semmap keeps all but t_l, see below).
# Keys: docs/configuration.md, "Site profiles".
name: orkla
pallet: {along_m: 0.8, depth_m: 1.2}   # EUR pallet, long side into the rack
aisle_width_m: 4.5                     # w_a
radius_m: 0.35                         # r
min_pole_points: 5                     # m
line_threshold: 0.75                   # t_l on λ2/λ3: the seed's 0.25 finds 28 poles in semmap's 0.1 m map
                                       # of orkla_like (goods beside every pole); 0.75 and the bay lattice: F1 1.0
