// A box with a named physical volume and named physical surfaces; surface 1 belongs to
// two groups ("sides" and "both"), so that the "first physical group wins" rule is tested
// (and, in .msh 2.2, Gmsh's habit of writing such elements once per group).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 2, 1, 1};
Physical Volume("rock", 7) = {1};
Physical Surface("bottom", 3) = {5};
Physical Surface("sides", 4) = {1, 2};
Physical Surface("both", 9) = {1};
Mesh.MeshSizeMax = 0.5;
