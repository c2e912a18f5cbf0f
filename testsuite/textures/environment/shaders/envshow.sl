/* envshow.sl -- the environment along the direction a lat-long map puts at (s, t): the
   RI spec's (cos lon cos lat, sin lon cos lat, sin lat), longitude 2 PI s, latitude
   PI (1/2 - t). On a map whose texels hold their own place, it shows (s, t, 0). */
surface envshow(string envname = "")
{
    float lon = 2 * PI * s;
    float lat = PI * (0.5 - t);
    vector R = vector(cos(lon) * cos(lat), sin(lon) * cos(lat), sin(lat));
    Ci = color environment(envname, R);
    Oi = 1;
}
