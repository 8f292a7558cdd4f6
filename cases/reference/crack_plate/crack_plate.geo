// Crack plate: 1 m x 1 m plane-strain plate with a central straight crack of
// length 0.1 m at 45 degrees, centred at (0.505, 0.5) (see cases/crack_plate.toml).
//
// The crack is meshed as an embedded line: its nodes are shared by the elements
// on both sides here, and run_reference.py duplicates the interior crack nodes
// (all but the two tips) to open the zero-width, traction-free slit.
//
// Mesh-size parameters (override with  gmsh -setnumber NAME VALUE):
//   lc_far  element size far from the crack
//   lc_tip  element size at the two crack tips
//   grade   growth of the element size with distance d from the nearer tip:
//           size = lc_tip + grade * d, capped at lc_far (geometric grading,
//           suited to the r^-1/2 singular tip field)

//   plate_x0, plate_y0, plate_L   lower-left corner and side of the plate;
//           the defaults are the SPH model's [0,1] x [0,1]; the validation
//           run of run_reference.py uses a 10 m plate around the same crack.

DefineConstant[ lc_far = {0.02, Name "lc_far"},
                lc_tip = {5e-4, Name "lc_tip"},
                grade  = {0.2,  Name "grade"},
                plate_x0 = {0, Name "plate_x0"},
                plate_y0 = {0, Name "plate_y0"},
                plate_L  = {1, Name "plate_L"} ];

// Plate corners, counter-clockwise from the lower left.
Point(1) = {plate_x0, plate_y0, 0, lc_far};
Point(2) = {plate_x0 + plate_L, plate_y0, 0, lc_far};
Point(3) = {plate_x0 + plate_L, plate_y0 + plate_L, 0, lc_far};
Point(4) = {plate_x0, plate_y0 + plate_L, 0, lc_far};
// Crack tips: centre (0.505, 0.5) -/+ 0.05 * (1, 1)/sqrt(2).
Point(5) = {0.469645, 0.464645, 0, lc_tip};
Point(6) = {0.540355, 0.535355, 0, lc_tip};

Line(1) = {1, 2};  // bottom
Line(2) = {2, 3};  // right
Line(3) = {3, 4};  // top
Line(4) = {4, 1};  // left
Line(5) = {5, 6};  // crack, from tip A (s = -0.05) to tip B (s = +0.05)

Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Line{5} In Surface{1};  // conforming: element edges lie on the crack

Physical Curve("bottom", 1) = {1};
Physical Curve("right", 2) = {2};
Physical Curve("top", 3) = {3};
Physical Curve("left", 4) = {4};
Physical Curve("crack", 5) = {5};
Physical Point("tipA", 6) = {5};
Physical Point("tipB", 7) = {6};
Physical Point("corner_ll", 8) = {1};
Physical Point("corner_lr", 9) = {2};
Physical Surface("plate", 10) = {1};

// Size field: linear growth with distance from the tips.
Field[1] = Distance;
Field[1].PointsList = {5, 6};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = lc_tip;
Field[2].SizeMax = lc_far;
Field[2].DistMin = 0;
Field[2].DistMax = (lc_far - lc_tip) / grade;
Background Field = 2;

Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Mesh.Algorithm = 6;          // Frontal-Delaunay: well-shaped triangles
Mesh.ElementOrder = 2;       // 6-node triangles -> CalculiX CPE6
Mesh.SecondOrderLinear = 1;  // straight edges, mid-side nodes at mid-points
Mesh.MshFileVersion = 2.2;   // simple ASCII format parsed by run_reference.py
