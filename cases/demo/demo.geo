// Demonstration box, 50 x 50 x 200 mm: x, y in [0, 0.05] m, z in [0, 0.2] m: small enough to run in
// seconds. Gas enters through the bottom face (inlet, z = 0) and leaves through the top (outlet, z = 0.2).
//
// Parameters (override with gmsh -setnumber Parameters/size 0.005, or cgdem's mesh size / elements):
//   Parameters/size        target cell edge [m]. Each side of length L gets Round(L / size) cells, so the
//                          cells are L / Round(L / size) long: at 5 mm that is 10 x 10 x 40 cells of
//                          5 mm cubes.
//   Parameters/hexahedra   1: structured hexahedra (extrusion with layers, recombined);
//                          0: unstructured tetrahedra with edge length ~ size.
SetFactory("Built-in");

size = DefineNumber[ 0.005, Name "Parameters/size" ];
hexahedra = DefineNumber[ 1, Name "Parameters/hexahedra", Choices{0, 1} ];

width = 0.05;    // [m] along x and y
height = 0.2;    // [m] along z

nWidth = Round(width / size);
nHeight = Round(height / size);
If (nWidth < 1)
  nWidth = 1;
EndIf
If (nHeight < 1)
  nHeight = 1;
EndIf

Point(1) = {0, 0, 0, size};
If (hexahedra)
  edge[] = Extrude{width, 0, 0}{ Point{1}; Layers{nWidth}; };
  base[] = Extrude{0, width, 0}{ Line{edge[1]}; Layers{nWidth}; Recombine; };
  column[] = Extrude{0, 0, height}{ Surface{base[1]}; Layers{nHeight}; Recombine; };
Else
  Mesh.MeshSizeMax = size;
  Mesh.MeshSizeMin = size;
  edge[] = Extrude{width, 0, 0}{ Point{1}; };
  base[] = Extrude{0, width, 0}{ Line{edge[1]}; };
  column[] = Extrude{0, 0, height}{ Surface{base[1]}; };
EndIf

// Extrude returns {top, volume, side surfaces...}.
Physical Surface("inlet") = {base[1]};
Physical Surface("outlet") = {column[0]};
Physical Surface("walls") = {column[2], column[3], column[4], column[5]};
Physical Volume("bed") = {column[1]};
