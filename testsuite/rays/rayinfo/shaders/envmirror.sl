/* A mirror that reads its reflection from environment("raytrace"). */
surface envmirror()
{
    vector R = reflect(normalize(I), normalize(N));
    Ci = color environment("raytrace", R, "bias", 0.001, "label", "mirror");
    Oi = 1;
}
