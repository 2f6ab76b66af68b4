// Fenistein & van Hecke's split-bottom cell (Nature 425, 256 (2003)): no inner cylinder, a
// static bottom disk r < R_s and a bottom ring r > R_s rotating with the outer cylinder, in the
// r-z half plane 0 < r < R_o, 0 < z < H, points (r, z, 0). The inner boundary is the axis r = 0
// (boundary id 5, u_theta = 0). Graded as thesis_cell.geo: Nr cells in r (in proportion on
// either side of the split, growing by Gr away from it), Nz cells in z growing by Gz upwards.
// Physical curve tags are the boundary ids of meshes/README.md. Regenerate the .msh with
// scripts/make_meshes.sh. Used by parameter_files/split_bottom_disk.prm.
DefineConstant[ Rs = 0.085, Ro = 0.110, H = 0.034 ];
DefineConstant[ Nr = 48, Nz = 20, Gr = 1.08, Gz = 1.05 ];

Nin = Floor(Nr * Rs / Ro + 0.5);
If (Nin < 1)
  Nin = 1;
EndIf
If (Nin > Nr - 1)
  Nin = Nr - 1;
EndIf
Nout = Nr - Nin;

Point(1) = {0, 0, 0};
Point(2) = {Rs, 0, 0};
Point(3) = {Ro, 0, 0};
Point(4) = {Ro, H, 0};
Point(5) = {Rs, H, 0};
Point(6) = {0, H, 0};

Line(1) = {2, 1}; // static bottom disk
Line(2) = {2, 3}; // rotating bottom ring
Line(3) = {3, 4}; // outer wall
Line(4) = {5, 4}; // free surface, outer part
Line(5) = {5, 6}; // free surface, inner part
Line(6) = {1, 6}; // axis r = 0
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

Physical Curve(5) = {6};    // axis r = 0: u_theta = 0
Physical Curve(1) = {3};    // outer wall r = R_o: rotating
Physical Curve(2) = {1};    // static bottom disk z = 0, r < R_s
Physical Curve(3) = {2};    // rotating bottom ring z = 0, r > R_s
Physical Curve(4) = {4, 5}; // free surface z = H
Physical Surface(1) = {1, 2};
