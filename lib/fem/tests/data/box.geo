// Box [0,1] x [0,0.5] x [0,0.4] with plane faces, each its own physical group, for patch tests of
// symmetry (roller) supports. Structured (transfinite, hexahedra when recombined) and graded
// (progressions along x and y) so that the elements differ in size and shape ratio.
DefineConstant[ lc = {0.25, Name "Parameters/lc"} ];
a = 1.0; b = 0.5; c = 0.4;
Point(1) = {0, 0, 0}; Point(2) = {a, 0, 0}; Point(3) = {a, b, 0}; Point(4) = {0, b, 0};
Point(5) = {0, 0, c}; Point(6) = {a, 0, c}; Point(7) = {a, b, c}; Point(8) = {0, b, c};
Line(1) = {1, 2}; Line(2) = {4, 3}; Line(3) = {5, 6}; Line(4) = {8, 7};     // along x
Line(5) = {1, 4}; Line(6) = {2, 3}; Line(7) = {5, 8}; Line(8) = {6, 7};     // along y
Line(9) = {1, 5}; Line(10) = {2, 6}; Line(11) = {3, 7}; Line(12) = {4, 8};  // along z
Curve Loop(1) = {1, 6, -2, -5};   Plane Surface(1) = {1};  // z = 0
Curve Loop(2) = {3, 8, -4, -7};   Plane Surface(2) = {2};  // z = c
Curve Loop(3) = {1, 10, -3, -9};  Plane Surface(3) = {3};  // y = 0
Curve Loop(4) = {2, 11, -4, -12}; Plane Surface(4) = {4};  // y = b
Curve Loop(5) = {5, 12, -7, -9};  Plane Surface(5) = {5};  // x = 0
Curve Loop(6) = {6, 11, -8, -10}; Plane Surface(6) = {6};  // x = a
Surface Loop(1) = {1:6};
Volume(1) = {1};
Transfinite Curve{1:4} = Ceil(a / lc) + 1 Using Progression 1.5;
Transfinite Curve{5:8} = Ceil(b / lc) + 1 Using Progression 0.7;
Transfinite Curve{9:12} = Ceil(c / lc) + 1;
Transfinite Surface{1:6};
Transfinite Volume{1};
Physical Surface("z0") = {1};
Physical Surface("z1") = {2};
Physical Surface("y0") = {3};
Physical Surface("y1") = {4};
Physical Surface("x0") = {5};
Physical Surface("x1") = {6};
Physical Volume("body") = {1};
