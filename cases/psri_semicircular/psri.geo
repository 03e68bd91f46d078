// Flat-backed semi-circular column (PSRI-type): the cross-section is the part of a circle of radius R on
// one side of a chord, the chord being the flat wall. The flat wall lies in the plane y = 0 and spans
// x in [-width/2, width/2]; the column reaches depth `depth` at x = 0, and is extruded along z.
//
// The circle centre sits on the x = 0 axis at distance c from the flat wall, inside the column
// (depth > width/2, so the section is more than a half circle). From the chord and the depth:
//   (width/2)^2 = R^2 - c^2  and  depth = R + c
//   =>  R - c = (width/2)^2 / depth,  R = (depth + (width/2)^2 / depth) / 2,  c = depth - R
// For width 0.2858 m and depth 0.1517 m: R = 0.14316 m, c = 0.00854 m.
//
// Height 3.0 m by default: a settled bed of about 1.66 m plus more than 1 m of freeboard.
//
// Parameters (gmsh -setnumber Parameters/size 0.02, or cgdem's mesh size / elements):
//   Parameters/size        target cell edge [m], 11 mm by default; the height gets Round(height / size)
//                          layers.
//   Parameters/hexahedra   1: hex-dominant: the cross-section is meshed with quadrangles (default 2-D
//                          algorithm + recombination) and extruded in layers, so cells are hexahedra, and
//                          prisms wherever a triangle is left in the section;
//                          0: unstructured tetrahedra.
SetFactory("Built-in");

size = DefineNumber[ 0.011, Name "Parameters/size" ];
hexahedra = DefineNumber[ 1, Name "Parameters/hexahedra", Choices{0, 1} ];

width = 0.2858;    // [m] chord along the flat wall
depth = 0.1517;    // [m] maximum depth perpendicular to the flat wall
height = 3.0;      // [m]

halfWidth = width / 2;
radius = (depth + halfWidth^2 / depth) / 2;
centreOffset = depth - radius;

nHeight = Round(height / size);
If (nHeight < 1)
  nHeight = 1;
EndIf

Point(1) = {-halfWidth, 0, 0, size};
Point(2) = {halfWidth, 0, 0, size};
Point(3) = {0, centreOffset, 0, size};   // circle centre
Point(4) = {0, depth, 0, size};          // deepest point of the arc

Line(1) = {1, 2};          // flat wall
Circle(2) = {2, 3, 4};     // each arc spans less than pi, as gmsh's Circle requires
Circle(3) = {4, 3, 1};
Curve Loop(1) = {1, 2, 3};
Plane Surface(1) = {1};

If (hexahedra)
  // Default 2-D algorithm: Mesh.Algorithm = 8 (Frontal-Delaunay for quads) crashes gmsh 4.8 on this extrusion.
  Recombine Surface{1};
  column[] = Extrude{0, 0, height}{ Surface{1}; Layers{nHeight}; Recombine; };
Else
  Mesh.MeshSizeMax = size;
  column[] = Extrude{0, 0, height}{ Surface{1}; };
EndIf

// Extrude returns {top, volume, side surfaces...}.
Physical Surface("inlet") = {1};
Physical Surface("outlet") = {column[0]};
Physical Surface("walls") = {column[2], column[3], column[4]};
Physical Volume("bed") = {column[1]};
