// The thesis split-bottom ring cell (split_bottom_dry.prm) in the r-z half plane, points
// (r, z, 0): the same mesh as granflow's generated one (solver/split_bottom_mesh.cc) for the same
// Mesh/Radial cells, Radial grading, Vertical cells and Vertical grading: Nr cells in r, split
// between [R_i, R_s] and [R_s, R_o] in proportion to their lengths, growing geometrically by Gr
// away from the split; Nz cells in z growing by Gz from the bottom. Physical curve tags are the
// boundary ids of meshes/README.md. Regenerate the .msh with scripts/make_meshes.sh
// (e.g. gmsh -2 -format msh22 -setnumber Nr 24 -setnumber Nz 10 thesis_cell.geo).
DefineConstant[ Ri = 0.0147, Rs = 0.085, Ro = 0.110, H = 0.040 ];
DefineConstant[ Nr = 48, Nz = 20, Gr = 1.08, Gz = 1.05 ];

// Cells inside / outside the split as std::lround(Nr (R_s - R_i) / (R_o - R_i)), at least one.
Nin = Floor(Nr * (Rs - Ri) / (Ro - Ri) + 0.5);
If (Nin < 1)
  Nin = 1;
EndIf
If (Nin > Nr - 1)
  Nin = Nr - 1;
EndIf
Nout = Nr - Nin;

Point(1) = {Ri, 0, 0};
Point(2) = {Rs, 0, 0};
Point(3) = {Ro, 0, 0};
Point(4) = {Ro, H, 0};
Point(5) = {Rs, H, 0};
Point(6) = {Ri, H, 0};

// Radial curves start at the split (smallest cell there), vertical ones at the bottom.
Line(1) = {2, 1}; // inner bottom
Line(2) = {2, 3}; // outer bottom
Line(3) = {3, 4}; // outer wall
Line(4) = {5, 4}; // free surface, outer part
Line(5) = {5, 6}; // free surface, inner part
Line(6) = {1, 6}; // inner wall
Line(7) = {2, 5}; // r = R_s (interior)

Curve Loop(1) = {-1, 7, 5, -6};
Plane Surface(1) = {1};
Curve Loop(2) = {2, 3, -4, -7};
Plane Surface(2) = {2};

Transfinite Curve{1, 5} = Nin + 1 Using Progression Gr;
Transfinite Curve{2, 4} = Nout + 1 Using Progression Gr;
Transfinite Curve{3, 6, 7} = Nz + 1 Using Progression Gz;
Transfinite Surface{1} = {1, 2, 5, 6};
Transfinite Surface{2} = {2, 3, 4, 5};
Recombine Surface{1, 2};

Physical Curve(0) = {6};    // inner wall r = R_i: static
Physical Curve(1) = {3};    // outer wall r = R_o: rotating
Physical Curve(2) = {1};    // inner bottom z = 0, r < R_s: static
Physical Curve(3) = {2};    // outer bottom z = 0, r > R_s: rotating
Physical Curve(4) = {4, 5}; // free surface z = H
Physical Surface(1) = {1, 2};
