/* cone.sl -- what "samples" rays from one point "from" spread over the cone of half-angle
   "angle" around "up" bring back: trace()'s colour, or transmission()'s light along
   segments "reach" long. Every point of the surface answers for the same point, so the
   picture is one value. */
surface cone(point from = point(0, 0, 10); vector up = vector(0, 1, 0);
             float angle = 0.8, samples = 256, reach = 4; string mode = "trace")
{
    if (mode == "trace")
        Ci = trace(from, up, "samples", samples, "samplecone", angle);
    else
        Ci = transmission(from, from + reach * normalize(up), "samples", samples,
                          "samplecone", angle);
    Oi = 1;
}
