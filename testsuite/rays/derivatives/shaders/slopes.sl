/* What a grid's neighbours give: on a bilinear patch whose s and t are its u and v,
 * Du(s) and Dv(t) are 1, and calculatenormal(P) points along Ng. A hit shaded without
 * its neighbours would give 0, 0 and a blue of 1. */
surface slopes()
{
    normal n = normalize(calculatenormal(P));
    Ci = color(Du(s), Dv(t), length(n - normalize(Ng)));
    Oi = 1;
}
