/* A mirror that lets through what its opacity does not hide. */
surface seethrough()
{
    Ci = Os * trace(P, reflect(normalize(I), normalize(N)));
    Oi = Os;
}
