// Exercises the .geo subset: variables, arithmetic, functions, newp/newl/newll/news,
// Line Loop and Curve Loop, negative (reversed) lines, options, mesh-only statements.
Mesh.Algorithm = 6;
Geometry.Tolerance = 1e-8;
SetFactory("Built-in");
L = 2;                 // half the box side
h = L / 10;
a = -2^2;              // -4: ^ binds tighter than unary minus
b = (1 + 2) * 3 - 4 / 2 % 3;   // 9 - (2 % 3) = 7
c = Sqrt(16) + Fabs(-1) + Max(2, 3) + Atan2(0, 1) + Cos(0) + Exp(0) + Log(1); // 4+1+3+0+1+1+0 = 10
d = a < 0 ? 1 : 0;
d += 1;                // 2
/* a block comment
   over two lines */
// The domain box [-L, L]^3 as six plane surfaces.
p1 = newp; Point(p1) = {-L, -L, -L, h};
p2 = newp; Point(p2) = { L, -L, -L, h};
p3 = newp; Point(p3) = { L,  L, -L, h};
p4 = newp; Point(p4) = {-L,  L, -L, h};
p5 = newp; Point(p5) = {-L, -L,  L, h};
p6 = newp; Point(p6) = { L, -L,  L, h};
p7 = newp; Point(p7) = { L,  L,  L, h};
p8 = newp; Point(p8) = {-L,  L,  L, h};
Line(1) = {p1, p2}; Line(2) = {p2, p3}; Line(3) = {p3, p4}; Line(4) = {p4, p1};
Line(5) = {p5, p6}; Line(6) = {p6, p7}; Line(7) = {p7, p8}; Line(8) = {p8, p5};
Line(9) = {p1, p5}; Line(10) = {p2, p6}; Line(11) = {p3, p7}; Line(12) = {p4, p8};
Curve Loop(1) = {1, 2, 3, 4};      Plane Surface(1) = {1};
Curve Loop(2) = {5, 6, 7, 8};      Plane Surface(2) = {2};
Line Loop(3) = {1, 10, -5, -9};    Plane Surface(3) = {3};
Line Loop(4) = {2, 11, -6, -10};   Plane Surface(4) = {4};
Line Loop(5) = {3, 12, -7, -11};   Plane Surface(5) = {5};
Line Loop(6) = {4, 9, -8, -12};    Plane Surface(6) = {6};
Surface Loop(1) = {1:6};
Volume(1) = {1};
Physical Volume("DOMAIN") = {1};
// Fracture 7: a triangle in z = 0 whose corners come from the expressions above.
q1 = newp; Point(q1) = {a / 4, 0, 0, h};          // (-1, 0, 0)
q2 = newp; Point(q2) = {b / 7, -d / 2, 0, h};     // (1, -1, 0)
q3 = newp; Point(q3) = {c / 10, 1, 0, h};         // (1, 1, 0)
l1 = newl; Line(l1) = {q1, q2};
l2 = newl; Line(l2) = {q2, q3};
l3 = newl; Line(l3) = {q3, q1};
ll = newll; Curve Loop(ll) = {l1, l2, l3};
s = news; Plane Surface(s) = {ll};
Physical Surface("FRACTURE_7") = {s};
Transfinite Line{l1, l2} = 4 / h Using Bump .5;
Line{l1} In Surface{3};
Surface{s} In Volume{1};
Recombine Surface{s};
Characteristic Length{q1, q2} = h;
Physical Surface("AUXILIARY") = {1:6};
