// Hexahedra, prisms, pyramids and tetrahedra in one conforming mesh (built-in kernel):
// a recombined square extruded in layers (hexahedra), a triangle beside it extruded in
// layers (prisms), and an unstructured volume on top of the hexahedra (tetrahedra, with
// pyramids on the quadrangles it shares with them).
h = 0.6;
Point(1) = {0, 0, 0, h}; Point(2) = {1, 0, 0, h}; Point(3) = {1, 1, 0, h}; Point(4) = {0, 1, 0, h};
Point(5) = {2, 0, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {2, 5}; Line(6) = {5, 3};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Curve Loop(2) = {5, 6, -2};
Plane Surface(2) = {2};
Transfinite Curve{1, 2, 3, 4, 5, 6} = 3;
Transfinite Surface{1};
Recombine Surface{1};
Transfinite Surface{2};
hex[] = Extrude {0, 0, 1} { Surface{1}; Layers{2}; Recombine; };
pri[] = Extrude {0, 0, 1} { Surface{2}; Layers{2}; Recombine; };
tet[] = Extrude {0, 0, 1} { Surface{hex[0]}; };
Physical Volume("hexes", 1) = {hex[1]};
Physical Volume("prisms", 2) = {pri[1]};
Physical Volume("tets", 3) = {tet[1]};
Physical Surface("bottom", 10) = {1, 2};
Physical Surface("top", 11) = {tet[0]};
Physical Curve("edge", 20) = {1};
Physical Point("corner", 30) = {1};
