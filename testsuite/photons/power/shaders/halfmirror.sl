/* halfmirror: a mirror reflecting half the light, in two rays along the same direction
 * of weights 0.3 and 0.2 (so a photon following it picks one of two calls). */
surface
halfmirror()
{
    normal Nf = faceforward(normalize(N), I);
    vector R = reflect(normalize(I), Nf);
    Ci = 0.3 * trace(P, R) + 0.2 * trace(P, R);
    Oi = 1;
}
