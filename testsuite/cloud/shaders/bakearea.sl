/* bakearea: bakes each micropolygon's middle, normal and area into a point cloud: all
 * point-based occlusion needs of the scene. */
surface
bakearea(string filename = "")
{
    normal Nn = normalize(N);
    bake3d(filename, "", P, Nn, "interpolate", 1, "_area", area(P));
    Ci = Cs;
    Oi = 1;
}
