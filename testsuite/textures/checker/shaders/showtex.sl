/* showtex.sl -- a texture's first channel, read at (s, t) scaled by freq */
surface showtex(string texname = ""; float freq = 1)
{
    float v = texture(texname, s * freq, t * freq);
    Ci = v;
    Oi = 1;
}
