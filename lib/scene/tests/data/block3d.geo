// Test box [0, width] x [0, depth] x [0, height], structured hexahedra when recombined, element
// size lc (scene check tests in 3D).
DefineConstant[ lc = {0.005, Name "Parameters/lc"} ];
DefineConstant[ width = {0.01, Name "Parameters/width"} ];
DefineConstant[ depth = {0.02, Name "Parameters/depth"} ];
DefineConstant[ height = {0.04, Name "Parameters/height"} ];
Point(1) = {0, 0, 0}; Point(2) = {width, 0, 0}; Point(3) = {width, depth, 0}; Point(4) = {0, depth, 0};
Point(5) = {0, 0, height}; Point(6) = {width, 0, height}; Point(7) = {width, depth, height}; Point(8) = {0, depth, height};
Line(1) = {1, 2}; Line(2) = {4, 3}; Line(3) = {5, 6}; Line(4) = {8, 7};
Line(5) = {1, 4}; Line(6) = {2, 3}; Line(7) = {5, 8}; Line(8) = {6, 7};
Line(9) = {1, 5}; Line(10) = {2, 6}; Line(11) = {3, 7}; Line(12) = {4, 8};
Curve Loop(1) = {1, 6, -2, -5};   Plane Surface(1) = {1};
Curve Loop(2) = {3, 8, -4, -7};   Plane Surface(2) = {2};
Curve Loop(3) = {1, 10, -3, -9};  Plane Surface(3) = {3};
Curve Loop(4) = {2, 11, -4, -12}; Plane Surface(4) = {4};
Curve Loop(5) = {5, 12, -7, -9};  Plane Surface(5) = {5};
Curve Loop(6) = {6, 11, -8, -10}; Plane Surface(6) = {6};
Surface Loop(1) = {1:6};
Volume(1) = {1};
Transfinite Curve{1:4} = Ceil(width / lc) + 1;
Transfinite Curve{5:8} = Ceil(depth / lc) + 1;
Transfinite Curve{9:12} = Ceil(height / lc) + 1;
Transfinite Surface{1:6};
Transfinite Volume{1};
Physical Surface("top") = {2};
Physical Volume("block") = {1};
