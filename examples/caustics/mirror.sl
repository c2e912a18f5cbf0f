/* mirror: a perfect mirror of reflectance Kr tinted by the surface colour, from
 * either side. */
surface
mirror(float Kr = 0.9)
{
    normal Nf = faceforward(normalize(N), I);
    vector R = reflect(normalize(I), Nf);
    Oi = Os;
    Ci = Oi * Kr * Cs * trace(P, R);
}
