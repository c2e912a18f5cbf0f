/* The standard `constant`, but reading the point it shades (to no effect): every hit on
   it is shaded, where hits on a `constant` surface are shaded once for the frame. */
surface painted()
{
    Oi = Os;
    Ci = Os * Cs + 0 * color(xcomp(P), ycomp(P), zcomp(P));
}
