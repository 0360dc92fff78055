// Rubber gate of Antoci et al. 2007 (CASES.md "antoci_gate"): x in [x0, x0 + thickness], y in
// [y0, y0 + length] (y0 = 0); clamped along its top edge (where the rigid support continues it upwards), free at
// its lower end, which starts at the floor (y = 0) without touching it. The wetted group is the
// left (upstream), bottom (free end) and right (downstream) faces. Structured mesh, Ceil(side / lc)
// elements per side; lc and the geometry parameters come from case.toml through ONELAB.
DefineConstant[ lc = {0.001, Name "Parameters/lc"} ];
DefineConstant[ x0 = {0.1, Name "Parameters/x0"} ];
DefineConstant[ length = {0.079, Name "Parameters/length"} ];
DefineConstant[ thickness = {0.005, Name "Parameters/thickness"} ];
// y0: the free end's clearance above the floor (0: the case; the timing study sets y0 = c with
// length = 0.079 - c so that the clamped top stays at the support).
DefineConstant[ y0 = {0, Name "Parameters/y0"} ];

Point(1) = {x0, y0, 0};
Point(2) = {x0 + thickness, y0, 0};
Point(3) = {x0 + thickness, y0 + length, 0};
Point(4) = {x0, y0 + length, 0};
Line(1) = {1, 2};  // bottom: the free end
Line(2) = {2, 3};  // right: downstream face
Line(3) = {3, 4};  // top: clamped
Line(4) = {4, 1};  // left: upstream face, holds the water back
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};

n_thick = Ceil(thickness / lc);
n_long = Ceil(length / lc);
Transfinite Curve{1, 3} = n_thick + 1;
Transfinite Curve{2, 4} = n_long + 1;
Transfinite Surface{1};

Physical Curve("clamp") = {3};
Physical Curve("wetted") = {4, 1, 2};
Physical Surface("gate") = {1};
