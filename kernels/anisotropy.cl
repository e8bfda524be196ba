/* Anisotropic highlights, docs/FORMAT.md "Anisotropic highlights": the specular exponent of Ashikhmin and Shirley
   (2000, "An Anisotropic Phong BRDF Model", J. Graphics Tools 5(2), eq. 4) without their normalisation and Fresnel
   factors, about the tangent T that the object's axis projects to on the shading normal. Only programs with
   PHONGCL_ANISOTROPY=1 include this file (phongcl.cl). The light loop (lighting.cl) uses it for
   materials with `anisotropy`, under both specular models. */

/* The tangent frame at a point with unit shading normal N, for the unit world-space axis a of the object
   (a = normalize(M3 axis), host/render/packed_scene.cpp): T = normalize(a - (a.N) N), B = N x T. Where
   |a - (a.N) N| <= 1e-6 (the axis along the normal) there is no tangent: T = B = 0, so that every t = H.T and
   b = H.B is 0 and anisotropic_exponent() gives the format's (shininess_u + shininess_v) / 2. */
inline void anisotropic_frame(float3 a, float3 N, float3* T, float3* B) {
  float3 t = a - dot(a, N) * N;
  float len = sqrt(dot(t, t));
  if (len > 1e-6f) {
    *T = t / len;
    *B = cross(N, *T);
  } else {
    *T = (float3)(0.0f);
    *B = (float3)(0.0f);
  }
}

/* e = su + (sv - su) b^2 / (t^2 + b^2), t = H.T and b = H.B, the format's form: su = sv = s gives e = s exactly (the
   difference is 0), hence exactly Blinn's highlight. The ratio does not change when H is scaled, so callers may pass
   t and b of the unnormalised l + v. Where t^2 + b^2 = 0 (no tangent, or H along N), e = (su + sv) / 2, written
   su + (sv - su) / 2 so that it cannot overflow and is s exactly when su = sv = s. */
inline lanef anisotropic_exponent(lanef t, lanef b, float su, float sv) {
  lanef q = t * t + b * b;
  lanef r = select(LANEF(0.5f), b * b / q, LANE_MASK(q > 0.0f));
  return su + (sv - su) * r;
}
