// texture() gives a float or a color: a point, vector or normal asked of it reads the
// float texture into each component, which is said; a color read is not.
surface baked(string map = "")
{
    point p = point texture(map, s, t); //~ 21: warning[SL0561]: `texture` gives a float or a color, not a point: the float form is read, its one channel put in each component
    color c = color texture(map, s, t);
    normal n = normal(comp(c, 0), comp(c, 1), comp(c, 2));
    Ci = c * (p . n);
}
