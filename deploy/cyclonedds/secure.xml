<?xml version="1.0" encoding="UTF-8" ?>
<!--
  DDS Security for wellclear (Cyclone DDS 0.10 built-in plugins), added to a
  network configuration: CYCLONEDDS_URI lists both, the network one first,

    export WELLCLEAR_PKI_DIR=$PWD/deploy/security/pki WELLCLEAR_DDS_IDENTITY=tracker
    export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml,file://$PWD/deploy/cyclonedds/secure.xml

  (docker-compose.secure.yml does the same with compose.xml). The PKI is made
  by deploy/security/make-pki.sh; each process names its own identity:

  - WELLCLEAR_PKI_DIR: the PKI folder (identity_ca.pem, permissions_ca.pem,
    governance.p7s, identities/<name>/{cert,key,permissions}).
  - WELLCLEAR_DDS_IDENTITY: the identity of this process (tracker, uav1, ...).
  - WELLCLEAR_DDS_SECURITY_LIBS (optional): where the plugins are; Debian's
    libddsc0debian puts them outside the loader's search path.

  Cyclone expands ${VAR} when it reads the file; a process without
  WELLCLEAR_DDS_IDENTITY or with a missing file fails to create its
  participant (the service exits 1 naming Cyclone's error).
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <Security>
      <Authentication>
        <Library path="${WELLCLEAR_DDS_SECURITY_LIBS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_auth.so"
                 initFunction="init_authentication" finalizeFunction="finalize_authentication" />
        <IdentityCA>file:${WELLCLEAR_PKI_DIR}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${WELLCLEAR_PKI_DIR}/identities/${WELLCLEAR_DDS_IDENTITY}/cert.pem</IdentityCertificate>
        <PrivateKey>file:${WELLCLEAR_PKI_DIR}/identities/${WELLCLEAR_DDS_IDENTITY}/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="${WELLCLEAR_DDS_SECURITY_LIBS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_ac.so"
                 initFunction="init_access_control" finalizeFunction="finalize_access_control" />
        <PermissionsCA>file:${WELLCLEAR_PKI_DIR}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${WELLCLEAR_PKI_DIR}/governance.p7s</Governance>
        <Permissions>file:${WELLCLEAR_PKI_DIR}/identities/${WELLCLEAR_DDS_IDENTITY}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="${WELLCLEAR_DDS_SECURITY_LIBS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_crypto.so"
                 initFunction="init_crypto" finalizeFunction="finalize_crypto" />
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
