// A unit box meshed with tetrahedra, no physical groups: Gmsh then saves every element
// (points, lines, triangles, tetrahedra) with its elementary entity.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Mesh.MeshSizeMax = 0.4;
