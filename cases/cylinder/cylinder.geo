// Cylindrical column, diameter 50 mm, height 150 mm, axis along z from (0, 0, 0): an O-grid of hexahedra.
// The cross-section is a square core (corners on the axes at half the radius) and four curved blocks
// between the core and the circle; every block is transfinite and
// recombined, so the section is all quadrangles, and extruding it in layers gives hexahedra only.
//
// Parameters (gmsh -setnumber Parameters/size 0.005, or cgdem's mesh.size / mesh.elements):
//   Parameters/size        target cell edge [m]: the core side gets Round(side / size) cells (at least 2),
//                          the radial blocks Round((R - c) / size) (at least 2), the height Round(height / size).
//   Parameters/hexahedra   1: the O-grid of hexahedra; 0: unstructured tetrahedra of edge ~ size.
// At 5 mm: a 4 x 4 core and four 4 x 3 curved blocks, 64 quadrangles, 30 layers: 1 920 hexahedra of about
// 6 x 6 x 5 mm.
//
// Physical groups: the names the boundary conditions of case.toml refer to.
//   inlet  (z = 0)  the distributor: velocity inlet for the gas, solid for parcels
//   outlet (z = H)  pressure outlet
//   walls           the cylinder
//   bed             the volume
SetFactory("Built-in");

size = DefineNumber[ 0.005, Name "Parameters/size" ];
hexahedra = DefineNumber[ 1, Name "Parameters/hexahedra", Choices{0, 1} ];

radius = 0.025;   // [m]
height = 0.15;    // [m]
// The core square has its corners on the axes at (+-c, 0) and (0, +-c), c = 0.5 R, so its sides are
// c Sqrt(2) long and face the four arcs.
c = 0.5 * radius;
coreSide = c * Sqrt(2);
nCore = Round(coreSide / size);
If (nCore < 2)
  nCore = 2;
EndIf
nRadial = Round((radius - c) / size);
If (nRadial < 2)
  nRadial = 2;
EndIf
nHeight = Round(height / size);
If (nHeight < 1)
  nHeight = 1;
EndIf

Point(1) = {0, 0, 0, size};            // axis: the arcs' centre
Point(2) = {c, 0, 0, size};            // core corners
Point(3) = {0, c, 0, size};
Point(4) = {-c, 0, 0, size};
Point(5) = {0, -c, 0, size};
Point(6) = {radius, 0, 0, size};       // on the circle, radially outside the core corners
Point(7) = {0, radius, 0, size};
Point(8) = {-radius, 0, 0, size};
Point(9) = {0, -radius, 0, size};

Line(1) = {2, 3};    // core sides
Line(2) = {3, 4};
Line(3) = {4, 5};
Line(4) = {5, 2};
Circle(5) = {6, 1, 7};   // quarter arcs
Circle(6) = {7, 1, 8};
Circle(7) = {8, 1, 9};
Circle(8) = {9, 1, 6};
Line(9) = {2, 6};    // spokes
Line(10) = {3, 7};
Line(11) = {4, 8};
Line(12) = {5, 9};

Curve Loop(1) = {1, 2, 3, 4};       Plane Surface(1) = {1};   // core
Curve Loop(2) = {9, 5, -10, -1};    Plane Surface(2) = {2};   // the four curved blocks
Curve Loop(3) = {10, 6, -11, -2};   Plane Surface(3) = {3};
Curve Loop(4) = {11, 7, -12, -3};   Plane Surface(4) = {4};
Curve Loop(5) = {12, 8, -9, -4};    Plane Surface(5) = {5};

If (hexahedra)
  Transfinite Curve{1, 2, 3, 4, 5, 6, 7, 8} = nCore + 1;
  Transfinite Curve{9, 10, 11, 12} = nRadial + 1;
  Transfinite Surface{1, 2, 3, 4, 5};
  Recombine Surface{1, 2, 3, 4, 5};
  column[] = Extrude{0, 0, height}{ Surface{1, 2, 3, 4, 5}; Layers{nHeight}; Recombine; };
Else
  Mesh.MeshSizeMax = size;
  column[] = Extrude{0, 0, height}{ Surface{1, 2, 3, 4, 5}; };
EndIf
// Extrude of several surfaces returns, per surface, {top, volume, sides...}: 1 + 1 + 4 entries each.
Physical Surface("inlet") = {1, 2, 3, 4, 5};
Physical Surface("outlet") = {column[0], column[6], column[12], column[18], column[24]};
// The cylinder wall: the side of each curved block made by extruding its arc (the block's second curve).
Physical Surface("walls") = {column[9], column[15], column[21], column[27]};
Physical Volume("bed") = {column[1], column[7], column[13], column[19], column[25]};
