# DDS Security for deploy/docker-compose.yml: every service joins with its
# own identity from a PKI made by deploy/security/make-pki.sh, mounted
# read-only, with deploy/cyclonedds/secure.xml on top of compose.xml.
#
#   deploy/security/make-pki.sh --out deploy/security/pki
#   chown 10001 deploy/security/pki/identities/*/key.pem   # the image's user reads its key
#   docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.secure.yml up -d
#
# The healthchecks run inside each container with its environment, so they
# use the service's identity too. Keep the identities in step with the
# services of docker-compose.yml (agentN flies uavN).
version: "2.4"

x-secure: &secure
  CYCLONEDDS_URI: file:///etc/wellclear/cyclonedds/compose.xml,file:///etc/wellclear/cyclonedds/secure.xml
  WELLCLEAR_PKI_DIR: /etc/wellclear/pki
x-pki: &pki
  - ./security/pki:/etc/wellclear/pki:ro

services:
  tracker:
    environment: { <<: *secure, WELLCLEAR_DDS_IDENTITY: tracker }
    volumes: *pki
  monitor:
    environment: { <<: *secure, WELLCLEAR_DDS_IDENTITY: monitor }
    volumes: *pki
  recorder:
    environment: { <<: *secure, WELLCLEAR_DDS_IDENTITY: recorder }
    volumes: *pki
  traffic:
    environment: { <<: *secure, WELLCLEAR_DDS_IDENTITY: traffic }
    volumes: *pki
  agent1:
    environment: { <<: *secure, WELLCLEAR_DDS_IDENTITY: uav1 }
    volumes: *pki
  agent2:
    environment: { <<: *secure, WELLCLEAR_DDS_IDENTITY: uav2 }
    volumes: *pki
  agent3:
    environment: { <<: *secure, WELLCLEAR_DDS_IDENTITY: uav3 }
    volumes: *pki
