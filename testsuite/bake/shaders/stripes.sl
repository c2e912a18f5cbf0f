/* stripes: a smooth pattern over (s, t), the value baked; it runs on across the
 * sphere's seam (s = 0 and 1 alike), so a filtered look-up there sees no edge. */
surface
stripes()
{
    Ci = color(0.5 + 0.5 * sin(2 * PI * s), t, 0.5 + 0.5 * sin(12 * PI * s) * cos(8 * t));
    Oi = 1;
}
