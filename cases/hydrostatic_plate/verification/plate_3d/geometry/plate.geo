// The hydrostatic_plate's plate in 3D (issue #15): span `length` along x from 0, `thickness` below
// the tank floor (z in [-thickness, 0], z vertical), `width` along y, y in [0, width]. Both ends
// clamped, the top face wetted, the two side faces y = 0 and y = width for the symmetry planes that
// make it the 2D plane-strain plate. Structured (transfinite) mesh, Ceil(side / lc) elements per side;
// lc and the parameters come from case.toml through ONELAB; hexahedra (Mesh.RecombineAll).
DefineConstant[ lc = {0.025, Name "Parameters/lc"} ];
DefineConstant[ span = {1.0, Name "Parameters/length"} ];
DefineConstant[ thickness = {0.05, Name "Parameters/thickness"} ];
DefineConstant[ width = {0.1, Name "Parameters/width"} ];

Point(1) = {0, 0, -thickness};    Point(2) = {span, 0, -thickness};
Point(3) = {span, width, -thickness};  Point(4) = {0, width, -thickness};
Point(5) = {0, 0, 0};     Point(6) = {span, 0, 0};
Point(7) = {span, width, 0};   Point(8) = {0, width, 0};
Line(1) = {1, 2}; Line(2) = {4, 3}; Line(3) = {5, 6}; Line(4) = {8, 7};     // along x (span)
Line(5) = {1, 4}; Line(6) = {2, 3}; Line(7) = {5, 8}; Line(8) = {6, 7};     // along y (width)
Line(9) = {1, 5}; Line(10) = {2, 6}; Line(11) = {3, 7}; Line(12) = {4, 8};  // along z (thickness)
Curve Loop(1) = {1, 6, -2, -5};   Plane Surface(1) = {1};  // bottom, z = -thickness
Curve Loop(2) = {3, 8, -4, -7};   Plane Surface(2) = {2};  // top, z = 0: wetted
Curve Loop(3) = {1, 10, -3, -9};  Plane Surface(3) = {3};  // side y = 0
Curve Loop(4) = {2, 11, -4, -12}; Plane Surface(4) = {4};  // side y = width
Curve Loop(5) = {5, 12, -7, -9};  Plane Surface(5) = {5};  // left end, x = 0
Curve Loop(6) = {6, 11, -8, -10}; Plane Surface(6) = {6};  // right end, x = span
Surface Loop(1) = {1:6};
Volume(1) = {1};

Transfinite Curve{1:4} = Ceil(span / lc) + 1;
Transfinite Curve{5:8} = Ceil(width / lc) + 1;
Transfinite Curve{9:12} = Ceil(thickness / lc) + 1;
Transfinite Surface{1:6};
Transfinite Volume{1};

Physical Surface("clamp") = {5, 6};
Physical Surface("wetted") = {2};
Physical Surface("sides") = {3, 4};
Physical Volume("plate") = {1};
