// 3D cantilever plate (cases/cantilever extruded in y): free span `length` along x from the
// clamped root face x = 0, `thickness` along z (the vertical: it bends in z), z in
// [-thickness/2, thickness/2], `width` along y, y in [-width/2, width/2]. Structured
// (transfinite) mesh with Ceil(side / lc) elements along each side; the solver sets lc and the
// parameters through ONELAB ("Parameters/...") and chooses element type and order
// (Mesh.RecombineAll: hexahedra; Mesh.ElementOrder 2: hex27, or hex20 with serendipity).
DefineConstant[ lc = {0.005, Name "Parameters/lc"} ];
DefineConstant[ span = {0.2, Name "Parameters/length"} ];
DefineConstant[ thickness = {0.02, Name "Parameters/thickness"} ];
DefineConstant[ width = {0.005, Name "Parameters/width"} ];

h = thickness / 2; w = width / 2;
Point(1) = {0, -w, -h};    Point(2) = {span, -w, -h};
Point(3) = {span, w, -h};  Point(4) = {0, w, -h};
Point(5) = {0, -w, h};     Point(6) = {span, -w, h};
Point(7) = {span, w, h};   Point(8) = {0, w, h};
Line(1) = {1, 2}; Line(2) = {4, 3}; Line(3) = {5, 6}; Line(4) = {8, 7};     // along x (span)
Line(5) = {1, 4}; Line(6) = {2, 3}; Line(7) = {5, 8}; Line(8) = {6, 7};     // along y (width)
Line(9) = {1, 5}; Line(10) = {2, 6}; Line(11) = {3, 7}; Line(12) = {4, 8};  // along z (thickness)
Curve Loop(1) = {1, 6, -2, -5};   Plane Surface(1) = {1};  // bottom, z = -h
Curve Loop(2) = {3, 8, -4, -7};   Plane Surface(2) = {2};  // top, z = h
Curve Loop(3) = {1, 10, -3, -9};  Plane Surface(3) = {3};  // side y = -w
Curve Loop(4) = {2, 11, -4, -12}; Plane Surface(4) = {4};  // side y = w
Curve Loop(5) = {5, 12, -7, -9};  Plane Surface(5) = {5};  // root, x = 0
Curve Loop(6) = {6, 11, -8, -10}; Plane Surface(6) = {6};  // tip, x = span
Surface Loop(1) = {1:6};
Volume(1) = {1};

Transfinite Curve{1:4} = Ceil(span / lc) + 1;
Transfinite Curve{5:8} = Ceil(width / lc) + 1;
Transfinite Curve{9:12} = Ceil(thickness / lc) + 1;
Transfinite Surface{1:6};
Transfinite Volume{1};

Physical Surface("clamp") = {5};
Physical Surface("tip") = {6};
Physical Surface("top") = {2};
Physical Surface("bottom") = {1};
Physical Surface("sides") = {3, 4};
Physical Volume("plate") = {1};
