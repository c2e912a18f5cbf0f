/* readpattern: the baked pattern read back with texture3d(): in red, its largest
 * difference from the pattern here; in green, whether the look-up found points. */
surface
readpattern(string filename = "")
{
    color c = 0;
    float found = texture3d(filename, P, normalize(N), "pattern", c);
    point Pw = transform("world", P);
    color want = color(0.5 + 0.5 * sin(3 * xcomp(Pw)), 0.5 + 0.5 * cos(2 * ycomp(Pw)),
                       0.5 + 0.25 * zcomp(Pw));
    color d = c - want;
    Ci = color(max(abs(comp(d, 0)), max(abs(comp(d, 1)), abs(comp(d, 2)))), found, 0);
    Oi = 1;
}
