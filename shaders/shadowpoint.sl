/* shadowpoint: pointlight with six shadow maps, one per axis direction, chosen by the
   direction from the light to the shaded point. */
light
shadowpoint(float intensity = 1; color lightcolor = 1; point from = point "shader" (0, 0, 0);
            string sfpx = "", sfnx = "", sfpy = "", sfny = "", sfpz = "", sfnz = "";
            float samples = 16; float width = 1; float blur = 0)
{
    illuminate(from) {
        vector Lw = vtransform("world", L);
        float ax = abs(xcomp(Lw)), ay = abs(ycomp(Lw)), az = abs(zcomp(Lw));
        string map = "";
        if (ax >= ay && ax >= az)
            map = xcomp(Lw) > 0 ? sfpx : sfnx;
        else if (ay >= az)
            map = ycomp(Lw) > 0 ? sfpy : sfny;
        else
            map = zcomp(Lw) > 0 ? sfpz : sfnz;
        color inshadow = 0;
        if (map != "")
            inshadow = shadow(map, Ps, "samples", samples, "width", width, "blur", blur);
        Cl = intensity * lightcolor * (1 - inshadow) / (L . L);
    }
}
