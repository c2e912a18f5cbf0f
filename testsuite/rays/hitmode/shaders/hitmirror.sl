/* A perfect mirror, its rays' hits given as `mode` says ("default": as the surface met
 * says, "shader" or "primitive"). */
surface hitmirror(string mode = "default")
{
    Ci = trace(P, reflect(normalize(I), normalize(N)), "hitmode", mode);
    Oi = 1;
}
