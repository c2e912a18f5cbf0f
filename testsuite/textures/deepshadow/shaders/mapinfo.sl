/* mapinfo.sl -- what textureinfo() says of a shadow map, as a colour: red 1 where its
   type is "shadow", green its width over 512, blue 1 where its matrices place the light
   (world (0, 5, 0)) at its camera's origin and the floor's centre below it (world
   (0, 0, 0)) at the middle of its screen. */
surface mapinfo(string mapname = "")
{
    uniform string kind = "";
    uniform float res[2] = {0, 0};
    uniform matrix view = 0, projection = 0;
    float typed = textureinfo(mapname, "type", kind);
    float sized = textureinfo(mapname, "resolution", res);
    float viewed = textureinfo(mapname, "viewingmatrix", view);
    float projected = textureinfo(mapname, "projectionmatrix", projection);
    /* Numbers, not places: the matrices take world coordinates. */
    point eye = transform(view, point(0, 5, 0));
    point middle = transform(projection, point(0, 0, 0));
    float placed = (viewed == 1 && projected == 1 && length(eye) < 1e-4
                    && abs(xcomp(middle)) < 1e-4 && abs(ycomp(middle)) < 1e-4) ? 1 : 0;
    Ci = color((typed == 1 && kind == "shadow") ? 1 : 0, sized * res[0] / 512, placed);
    Oi = 1;
}
