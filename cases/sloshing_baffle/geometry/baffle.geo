// Elastic baffle of Idelsohn et al. 2008 (CASES.md "sloshing_baffle"): x in [x0, x0 + thickness],
// y in [0, height], clamped along its base at the centre of the tank's bottom, free at its top. The
// wetted group is both faces and the tip: the oil runs over it at the shallow filling. Structured
// mesh: Ceil(thickness / lc) elements across (4 at lc = 1 mm, the paper's Table 4) and
// Ceil(height / element_length) along (25 and 40 for 57.4 and 114.8 mm at the paper's 2.296 and
// 2.87 mm). lc, element_length and the geometry come from case.toml through ONELAB.
DefineConstant[ lc = {0.001, Name "Parameters/lc"} ];
DefineConstant[ element_length = {0.002296, Name "Parameters/element_length"} ];
DefineConstant[ x0 = {0.3025, Name "Parameters/x0"} ];
DefineConstant[ height = {0.0574, Name "Parameters/height"} ];
DefineConstant[ thickness = {0.004, Name "Parameters/thickness"} ];

Point(1) = {x0, 0, 0};
Point(2) = {x0 + thickness, 0, 0};
Point(3) = {x0 + thickness, height, 0};
Point(4) = {x0, height, 0};
Line(1) = {1, 2};  // base: clamped to the tank's bottom
Line(2) = {2, 3};  // right face
Line(3) = {3, 4};  // tip
Line(4) = {4, 1};  // left face
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};

n_thick = Ceil(thickness / lc - 1e-9);
n_long = Ceil(height / element_length - 1e-9);
Transfinite Curve{1, 3} = n_thick + 1;
Transfinite Curve{2, 4} = n_long + 1;
Transfinite Surface{1};

Physical Curve("clamp") = {1};
Physical Curve("wetted") = {4, 3, 2};
Physical Surface("baffle") = {1};
