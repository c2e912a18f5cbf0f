/* infoshow.sl -- what textureinfo() says of a texture, as a colour: red its width over 512,
   green its channels over 4, blue 1 where its type is "texture"; black where none is found */
surface infoshow(string texname = "")
{
    uniform float res[2] = {0, 0};
    uniform float channels = 0;
    uniform string kind = "";
    float found = textureinfo(texname, "resolution", res);
    float counted = textureinfo(texname, "channels", channels);
    float typed = textureinfo(texname, "type", kind);
    Ci = color(found * res[0] / 512, counted * channels / 4,
               (typed == 1 && kind == "texture") ? 1 : 0);
    Oi = 1;
}
