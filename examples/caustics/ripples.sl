/* ripples: the tutorial's myDisplacement of section 4.4, ripples running round a
 * cylinder ("factor" of them along s, a half period each), whose folds throw the
 * caustic patterns of its figure 19. */
displacement
ripples(float factor = 50; float height = 0.01)
{
    float amp = height * sin(s * factor * PI);
    P += amp * normalize(N);
    N = calculatenormal(P);
}
