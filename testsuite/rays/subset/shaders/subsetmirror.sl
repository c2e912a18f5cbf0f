/* A perfect mirror whose rays meet only the members of the groups `subset` names (all
 * that rays see where it names none). */
surface subsetmirror(string subset = "")
{
    Ci = trace(P, reflect(normalize(I), normalize(N)), "subset", subset);
    Oi = 1;
}
