/* A mirror turned by the normal its points make with their neighbours: it reads them. */
surface smoothmirror()
{
    Ci = trace(P, reflect(normalize(I), normalize(calculatenormal(P))));
    Oi = 1;
}
