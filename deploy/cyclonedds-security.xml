<?xml version="1.0" encoding="UTF-8"?>
<!--
  DDS Security for a Quell process, layered over a network configuration: the launcher's
  --secure sets CYCLONEDDS_URI to "file://BASE.xml,file://THIS.xml" (Cyclone merges the
  sources in order), BASE being cyclonedds-loopback.xml or cyclonedds-multihost.xml.
  - QUELL_SECURITY_DIR: the credentials of deploy/security/make-credentials (absolute path);
  - QUELL_DDS_IDENTITY: this process's identity there (plant, servo, shaper, accel, learner);
  - QUELL_DDS_SECURITY_LIBDIR: where Debian's libddsc0debian put the three plugins.
  Without QUELL_SECURITY_DIR or QUELL_DDS_IDENTITY no participant is created: never a silent
  fallback to an open one.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Security>
      <Authentication>
        <Library path="${QUELL_DDS_SECURITY_LIBDIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_auth.so"
                 initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${QUELL_SECURITY_DIR:?QUELL_SECURITY_DIR must name the credentials directory}/ca.cert.pem</IdentityCA>
        <IdentityCertificate>file:${QUELL_SECURITY_DIR:?}/${QUELL_DDS_IDENTITY:?QUELL_DDS_IDENTITY must name this process's identity}.cert.pem</IdentityCertificate>
        <PrivateKey>file:${QUELL_SECURITY_DIR:?}/${QUELL_DDS_IDENTITY:?}.key.pem</PrivateKey>
      </Authentication>
      <Cryptographic>
        <Library path="${QUELL_DDS_SECURITY_LIBDIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_crypto.so"
                 initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
      <AccessControl>
        <Library path="${QUELL_DDS_SECURITY_LIBDIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_ac.so"
                 initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${QUELL_SECURITY_DIR:?}/ca.cert.pem</PermissionsCA>
        <Governance>file:${QUELL_SECURITY_DIR:?}/governance.p7s</Governance>
        <Permissions>file:${QUELL_SECURITY_DIR:?}/${QUELL_DDS_IDENTITY:?}.permissions.p7s</Permissions>
      </AccessControl>
    </Security>
  </Domain>
</CycloneDDS>
