/* mirror.sl -- a perfect mirror of an environment map, looked up in world space */
surface mirror(string envname = "")
{
    normal Nf = faceforward(normalize(N), I);
    vector R = reflect(normalize(I), Nf);
    Ci = color environment(envname, vtransform("world", R));
    Oi = 1;
}
