// A slice of the rect_bed column for the coarse-graining study: 75 mm wide (x), 30 mm deep (y), 700 mm
// tall (z), so the l = 1 reference (110 870 primary particles of 1.52 mm, a tenth of the paper's bed) runs
// on a 2-core workstation. Same groups as rect_bed.geo: inlet (z = 0), outlet (z = 0.7), walls.
//
// Parameters (cgdem's [mesh] size / elements set them):
//   Parameters/size        target cell edge [m]; each side of length L gets Round(L / size) cells
//                          (at 10 mm: 8 x 3 x 70 cells of 9.375 x 10 x 10 mm).
//   Parameters/hexahedra   1: structured hexahedra; 0: unstructured tetrahedra with edge ~ size.
SetFactory("Built-in");

size = DefineNumber[ 0.01, Name "Parameters/size" ];
hexahedra = DefineNumber[ 1, Name "Parameters/hexahedra", Choices{0, 1} ];

width = 0.075;   // [m] along x
depth = 0.03;    // [m] along y
height = 0.7;    // [m] along z

nWidth = Round(width / size);
nDepth = Round(depth / size);
nHeight = Round(height / size);
If (nWidth < 1)
  nWidth = 1;
EndIf
If (nDepth < 1)
  nDepth = 1;
EndIf
If (nHeight < 1)
  nHeight = 1;
EndIf

Point(1) = {0, 0, 0, size};
If (hexahedra)
  edge[] = Extrude{width, 0, 0}{ Point{1}; Layers{nWidth}; };
  base[] = Extrude{0, depth, 0}{ Line{edge[1]}; Layers{nDepth}; Recombine; };
  column[] = Extrude{0, 0, height}{ Surface{base[1]}; Layers{nHeight}; Recombine; };
Else
  Mesh.MeshSizeMax = size;
  Mesh.MeshSizeMin = size;
  edge[] = Extrude{width, 0, 0}{ Point{1}; };
  base[] = Extrude{0, depth, 0}{ Line{edge[1]}; };
  column[] = Extrude{0, 0, height}{ Surface{base[1]}; };
EndIf

// Extrude returns {top, volume, side surfaces...}.
Physical Surface("inlet") = {base[1]};
Physical Surface("outlet") = {column[0]};
Physical Surface("walls") = {column[2], column[3], column[4], column[5]};
Physical Volume("bed") = {column[1]};
