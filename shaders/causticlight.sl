/* causticlight: the light photons bring to a surface by mirrors and through glass,
 * read from the photon map its Attribute "photon" "causticmap" names (PRMan's second
 * pass; the map is made by a frame with Hider "photon"), gathering its
 * Attribute "photon" "estimator" photons. It lights from along each point's normal, as a
 * diffuse surface's diffuse() takes it whole, and is not seen by specular(). */
light
causticlight(float intensity = 1;
             output float __nonspecular = 1;)
{
    normal Ns = faceforward(normalize(N), Ps - E);
    illuminate(Ps + Ns) {
        Cl = intensity * caustic(Ps, Ns);
    }
}
