// Plate with a hole: 0.5 m x 0.5 m plane-strain plate, a circular hole of radius 0.1 m at
// (0.25, 0.25) (see cases/plate_hole.toml). Mesh-size parameters (gmsh -setnumber NAME VALUE):
//   lc_far   element size at the plate's edges
//   lc_hole  element size on the hole's edge, growing linearly to lc_far 0.1 m away
//   half     half the plate's side (0.25: the SPH plate; run_reference.py checks the
//            pipeline against Kirsch's infinite plate with a 5 m one)

DefineConstant[ lc_far = {0.01, Name "lc_far"},
                lc_hole = {0.001, Name "lc_hole"},
                half = {0.25, Name "half"} ];

Point(1) = {0.25 - half, 0.25 - half, 0, lc_far};
Point(2) = {0.25 + half, 0.25 - half, 0, lc_far};
Point(3) = {0.25 + half, 0.25 + half, 0, lc_far};
Point(4) = {0.25 - half, 0.25 + half, 0, lc_far};
Point(5) = {0.25, 0.25, 0, lc_hole};   // centre
Point(6) = {0.35, 0.25, 0, lc_hole};
Point(7) = {0.25, 0.35, 0, lc_hole};
Point(8) = {0.15, 0.25, 0, lc_hole};
Point(9) = {0.25, 0.15, 0, lc_hole};
Point(10) = {0.25 - half, 0.25, 0, lc_far};  // mid-points of the loaded edges: the supports
Point(11) = {0.25 + half, 0.25, 0, lc_far};

Line(1) = {1, 2};     // bottom
Line(2) = {2, 11};    // right, lower half
Line(3) = {11, 3};    // right, upper half
Line(4) = {3, 4};     // top
Line(5) = {4, 10};    // left, upper half
Line(6) = {10, 1};    // left, lower half
Circle(7) = {6, 5, 7};
Circle(8) = {7, 5, 8};
Circle(9) = {8, 5, 9};
Circle(10) = {9, 5, 6};

Curve Loop(1) = {1, 2, 3, 4, 5, 6};
Curve Loop(2) = {7, 8, 9, 10};
Plane Surface(1) = {1, 2};

Physical Curve("bottom", 1) = {1};
Physical Curve("right", 2) = {2, 3};
Physical Curve("top", 3) = {4};
Physical Curve("left", 4) = {5, 6};
Physical Curve("hole", 5) = {7, 8, 9, 10};
Physical Point("left_mid", 8) = {10};
Physical Point("right_mid", 9) = {11};
Physical Surface("plate", 10) = {1};

Field[1] = Distance;
Field[1].CurvesList = {7, 8, 9, 10};
Field[1].NumPointsPerCurve = 400;
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = lc_hole;
Field[2].SizeMax = lc_far;
Field[2].DistMin = 0;
Field[2].DistMax = 0.1 * (1 + 10 * (half - 0.25));  // the big plate grades over 2.35 m
Background Field = 2;

Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Mesh.Algorithm = 6;
Mesh.ElementOrder = 2;       // 6-node triangles -> CalculiX CPE6
Mesh.SecondOrderLinear = 0;  // mid-side nodes on the circle
Mesh.MshFileVersion = 2.2;
