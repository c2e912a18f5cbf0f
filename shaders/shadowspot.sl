/* shadowspot: spotlight attenuated by a shadow map (the tutorial's section 5). */
light
shadowspot(float intensity = 1; color lightcolor = 1;
           point from = point "shader" (0, 0, 0); point to = point "shader" (0, 0, 1);
           float coneangle = radians(30); float conedeltaangle = radians(5);
           float beamdistribution = 2; string shadowname = ""; float samples = 16;
           float width = 1; float blur = 0; float bias = -1)
{
    uniform vector A = normalize(to - from);
    illuminate(from, A, coneangle) {
        float cosangle = (L . A) / length(L);
        float atten = pow(cosangle, beamdistribution) / (L . L);
        atten *= smoothstep(cos(coneangle), cos(coneangle - conedeltaangle), cosangle);
        /* A colour: what coloured glass lets through, in a deep shadow map. */
        color inshadow = 0;
        if (shadowname != "") {
            if (bias >= 0)
                inshadow = shadow(shadowname, Ps, "samples", samples, "width", width,
                                  "blur", blur, "bias", bias);
            else
                inshadow = shadow(shadowname, Ps, "samples", samples, "width", width,
                                  "blur", blur);
        }
        Cl = atten * (1 - inshadow) * intensity * lightcolor;
    }
}
