// Straight circular pipe of diameter 1 m and length 6 m along x (inlet at x = 0, outlet at x = 6 m),
// structured hexahedra: the cross-section (the y-z plane) is an O-grid extruded in 12 layers of 0.5 m.
//
// The section is a wall ring of uniform radial spacing, so every wall-adjacent cell centre lies at the
// same distance from the wall (what a wall function needs), around a core disc meshed as a square with
// four blocks between the square and the ring. Each quarter of the ring has 8 cells along the arc (the
// flow is axisymmetric; the 32-sided polygon the wall faces make has 0.5 % less area over perimeter
// than the circle, which a test takes from the mesh).
//
// Parameters (gmsh -setnumber Parameters/size 0.05, or cgdem's mesh size):
//   Parameters/size   radial cell edge [m] in the wall ring and the core blocks, 50 mm by default; the
//                     wall-adjacent cell centres lie at size / 2 from the wall. The ring is
//                     Round(0.25 m / size) cells thick (at least 1). The azimuthal and axial counts are
//                     fixed.
SetFactory("Built-in");

size = DefineNumber[ 0.05, Name "Parameters/size" ];

radius = 0.5;      // [m]
length = 6.0;      // [m]
nQuarter = 8;      // cells along each quarter of the circumference
nAxial = 12;       // layers along the axis

nRing = Round(0.5 * radius / size);
If (nRing < 1)
  nRing = 1;
EndIf
ringInner = radius - nRing * size;
If (ringInner <= 0.1 * radius)
  Error("Parameters/size = %g m leaves no core inside the wall ring of the pipe", size);
  Abort;
EndIf
squareCorner = 0.5 * ringInner;   // distance of the core square's corners from the axis
nCore = Round((ringInner - squareCorner) / size);
If (nCore < 1)
  nCore = 1;
EndIf

Point(1) = {0, 0, 0, size};   // centre of the arcs
For i In {0:3}
  angle = Pi / 4 + i * Pi / 2;
  Point(10 + i) = {0, squareCorner * Cos(angle), squareCorner * Sin(angle), size};
  Point(20 + i) = {0, ringInner * Cos(angle), ringInner * Sin(angle), size};
  Point(30 + i) = {0, radius * Cos(angle), radius * Sin(angle), size};
EndFor
For i In {0:3}
  j = (i + 1) % 4;
  Line(110 + i) = {10 + i, 10 + j};         // core square edge
  Circle(120 + i) = {20 + i, 1, 20 + j};    // inner arc of the ring (a quarter circle: < pi, as gmsh needs)
  Circle(130 + i) = {30 + i, 1, 30 + j};    // wall arc
  Line(140 + i) = {10 + i, 20 + i};         // radial line through a core block
  Line(150 + i) = {20 + i, 30 + i};         // radial line through the ring
EndFor
Transfinite Curve{110:113, 120:123, 130:133} = nQuarter + 1;
Transfinite Curve{140:143} = nCore + 1;
Transfinite Curve{150:153} = nRing + 1;

Curve Loop(1) = {110, 111, 112, 113};
Plane Surface(1) = {1};
For i In {0:3}
  j = (i + 1) % 4;
  Curve Loop(10 + i) = {110 + i, 140 + j, -(120 + i), -(140 + i)};
  Plane Surface(10 + i) = {10 + i};
  Curve Loop(20 + i) = {120 + i, 150 + j, -(130 + i), -(150 + i)};
  Plane Surface(20 + i) = {20 + i};
EndFor
Transfinite Surface{1, 10:13, 20:23};
Recombine Surface{1, 10:13, 20:23};

// Extrude returns {top, volume, one side per curve of the surface's loop, in the loop's order}: the third
// curve of a ring block's loop is its wall arc.
tops[] = {};
volumes[] = {};
walls[] = {};
core[] = Extrude{length, 0, 0}{ Surface{1}; Layers{nAxial}; Recombine; };
tops[] += core[0];
volumes[] += core[1];
For i In {0:3}
  block[] = Extrude{length, 0, 0}{ Surface{10 + i}; Layers{nAxial}; Recombine; };
  tops[] += block[0];
  volumes[] += block[1];
  ring[] = Extrude{length, 0, 0}{ Surface{20 + i}; Layers{nAxial}; Recombine; };
  tops[] += ring[0];
  volumes[] += ring[1];
  walls[] += ring[4];
EndFor

Physical Surface("inlet") = {1, 10:13, 20:23};
Physical Surface("outlet") = {tops[]};
Physical Surface("wall") = {walls[]};
Physical Volume("pipe") = {volumes[]};
