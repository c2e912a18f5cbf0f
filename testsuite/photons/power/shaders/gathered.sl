/* gathered: the irradiance the photon map "map" says at each point, gathering
 * "estimator" photons. */
surface
gathered(string map = ""; float estimator = 200)
{
    Ci = photonmap(map, P, normalize(N), "estimator", estimator);
    Oi = 1;
}
