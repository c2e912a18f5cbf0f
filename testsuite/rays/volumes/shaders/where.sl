/* Colours a surface by where it is: red along x, green along z (world space). */
surface where(float x0 = -10, x1 = 10, z0 = -10, z1 = 20)
{
    point Pw = transform("world", P);
    Ci = color((xcomp(Pw) - x0) / (x1 - x0), (zcomp(Pw) - z0) / (z1 - z0), 0.25);
    Oi = 1;
}
