/* dirshow.sl -- the world direction of each point from the origin, as a colour:
   (d + 1) / 2. Seen from the origin on a sphere around it, the world an environment map
   of it should hold. */
surface dirshow()
{
    vector d = normalize(vtransform("world", vector(P)));
    Ci = (color(xcomp(d), ycomp(d), zcomp(d)) + 1) / 2;
    Oi = 1;
}
