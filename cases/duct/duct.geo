// Square duct, 20 x 20 mm cross-section, 200 mm long: x, y in [0, 0.02] m, z in [0, 0.2] m.
// Gas enters at z = 0 (inlet) and leaves at z = 0.2 (outlet); the four sides are walls.
// Parameters/size: target cell edge [m]; Parameters/hexahedra: 1 structured hexahedra, 0 tetrahedra.
SetFactory("Built-in");

size = DefineNumber[ 0.002, Name "Parameters/size" ];
hexahedra = DefineNumber[ 1, Name "Parameters/hexahedra", Choices{0, 1} ];

width = 0.02;
length = 0.2;
nWidth = Round(width / size);
nLength = Round(length / size);
If (nWidth < 1)
  nWidth = 1;
EndIf
If (nLength < 1)
  nLength = 1;
EndIf

Point(1) = {0, 0, 0, size};
If (hexahedra)
  edge[] = Extrude{width, 0, 0}{ Point{1}; Layers{nWidth}; };
  base[] = Extrude{0, width, 0}{ Line{edge[1]}; Layers{nWidth}; Recombine; };
  column[] = Extrude{0, 0, length}{ Surface{base[1]}; Layers{nLength}; Recombine; };
Else
  Mesh.MeshSizeMax = size;
  Mesh.MeshSizeMin = size;
  edge[] = Extrude{width, 0, 0}{ Point{1}; };
  base[] = Extrude{0, width, 0}{ Line{edge[1]}; };
  column[] = Extrude{0, 0, length}{ Surface{base[1]}; };
EndIf

Physical Surface("inlet") = {base[1]};
Physical Surface("outlet") = {column[0]};
Physical Surface("walls") = {column[2], column[3], column[4], column[5]};
Physical Volume("duct") = {column[1]};
