SetFactory("OpenCASCADE");
// the compact_ehps knuckle alone (squeal condense): knuckle_body.geo with its coupling faces
Include "knuckle_body.geo";
Physical Volume("KNUCKLE") = {10};
DefineConstant[ h_knuckle = {0.010, Name "tetrahedron size, m: 0.010 the medium corner's, 0.016 the coarse one's"} ];
Mesh.CharacteristicLengthMax = h_knuckle;  // a corner's knuckle size: the two meshes of the part coincide
Mesh.ElementOrder = 2;
Mesh.SecondOrderLinear = 1;  // straight-sided C3D10: every Jacobian positive
Mesh.SaveGroupsOfNodes = 1;
