/* caustic: AIR's caustic light, the light photons bring to a surface by mirrors and
 * through glass. The lights declared under Attribute "light" "nphotons" n send their
 * photons before the frame renders; each surface gathers its Attribute "caustic"
 * "ngather" nearest (75 unless said) within "maxpixeldist" pixels (20 unless said). If the
 * surface names a file by Attribute "photon" "causticmap", that map is read instead. It
 * lights from along each point's normal and is not seen by specular(). */
light
caustic(float intensity = 1;
        output float __nonspecular = 1;)
{
    normal Ns = faceforward(normalize(N), Ps - E);
    illuminate(Ps + Ns) {
        Cl = intensity * caustic(Ps, Ns);
    }
}
