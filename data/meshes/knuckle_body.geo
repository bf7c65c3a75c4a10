// knuckle_body.geo: the compact_ehps knuckle as a hub and five arms (m), volume 10; included by
// knuckle.geo (the knuckle alone) and corner.geo (the brake corner), so both models share the part.
wc[] = {0.000, 0.725, 0.290};
Cylinder(1) = {0, 0.705, 0.290, 0, 0.04, 0, 0.045};
Cylinder(2) = {0, 0.725, 0.290, 0.005, -0.060, -0.160, 0.014};
Cylinder(3) = {0, 0.725, 0.290, -0.135, -0.095, 0.020, 0.012};
Cylinder(4) = {0, 0.725, 0.290, -0.010, -0.085, 0.110, 0.016};
Cylinder(5) = {0, 0.725, 0.290, -0.080, -0.060, 0.070, 0.011};
Cylinder(6) = {0, 0.725, 0.290, -0.080, -0.060, -0.070, 0.011};
BooleanUnion(10) = { Volume{1}; Delete; }{ Volume{2,3,4,5,6}; Delete; };
// its coupling faces, taken right after the part is made (nothing else exists yet to catch)
e = 0.004;
Physical Surface("F_WC") = Surface In BoundingBox{-0.05, 0.745-e, 0.24, 0.05, 0.745+e, 0.34};
Physical Surface("F_LCA") = Surface In BoundingBox{0.005-0.02, 0.665-0.02, 0.130-0.02, 0.005+0.02, 0.665+0.02, 0.130+0.02};
Physical Surface("F_TIE") = Surface In BoundingBox{-0.135-0.02, 0.630-0.02, 0.310-0.02, -0.135+0.02, 0.630+0.02, 0.310+0.02};
Physical Surface("F_STRUT") = Surface In BoundingBox{-0.010-0.025, 0.640-0.025, 0.400-0.025, -0.010+0.025, 0.640+0.025, 0.400+0.025};
Physical Surface("F_CALU") = Surface In BoundingBox{-0.080-0.018, 0.665-0.018, 0.360-0.018, -0.080+0.018, 0.665+0.018, 0.360+0.018};
Physical Surface("F_CALL") = Surface In BoundingBox{-0.080-0.018, 0.665-0.018, 0.220-0.018, -0.080+0.018, 0.665+0.018, 0.220+0.018};
