/* A perfect mirror: the colour the reflected ray meets. */
surface mirror()
{
    Ci = trace(P, reflect(normalize(I), normalize(N)));
    Oi = 1;
}
