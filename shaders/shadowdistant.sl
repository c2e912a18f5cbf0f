/* shadowdistant: distantlight attenuated by a shadow map. */
light
shadowdistant(float intensity = 1; color lightcolor = 1;
              point from = point "shader" (0, 0, 0); point to = point "shader" (0, 0, 1);
              string shadowname = ""; float samples = 16; float width = 1; float blur = 0)
{
    solar(to - from, 0.0) {
        color inshadow = 0;
        if (shadowname != "")
            inshadow = shadow(shadowname, Ps, "samples", samples, "width", width, "blur", blur);
        Cl = intensity * lightcolor * (1 - inshadow);
    }
}
