// Elastic plate of Liao, Hu & Sueyoshi 2015 (CASES.md "liao_2d"): x in [x0, x0 + thickness],
// y in [0, height], clamped along its base on the tank floor, free at its top. The wetted group is
// the upstream (left) face, the top (free end) and the downstream (right) face: the front takes
// the impact, the jet off the right wall falls back onto the rear, water runs over the tip.
// Structured mesh, Ceil(side / lc) elements per side; lc and the geometry parameters come from
// case.toml through ONELAB.
DefineConstant[ lc = {0.002, Name "Parameters/lc"} ];
DefineConstant[ x0 = {0.596, Name "Parameters/x0"} ];
DefineConstant[ height = {0.09, Name "Parameters/height"} ];
DefineConstant[ thickness = {0.004, Name "Parameters/thickness"} ];

Point(1) = {x0, 0, 0};
Point(2) = {x0 + thickness, 0, 0};
Point(3) = {x0 + thickness, height, 0};
Point(4) = {x0, height, 0};
Line(1) = {1, 2};  // base: clamped to the floor
Line(2) = {2, 3};  // right: downstream face
Line(3) = {3, 4};  // top: the free end
Line(4) = {4, 1};  // left: upstream face, takes the impact
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};

n_thick = Ceil(thickness / lc);
n_high = Ceil(height / lc);
Transfinite Curve{1, 3} = n_thick + 1;
Transfinite Curve{2, 4} = n_high + 1;
Transfinite Surface{1};

Physical Curve("clamp") = {1};
Physical Curve("wetted") = {4, 3, 2};
Physical Surface("plate") = {1};
