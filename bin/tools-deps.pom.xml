<?xml version="1.0" encoding="UTF-8"?>
<!-- Used only by bin/clj when no Clojure CLI is installed: Maven fetches
     tools.deps, which then resolves deps.edn exactly as the CLI would. -->
<project xmlns="http://maven.apache.org/POM/4.0.0">
  <modelVersion>4.0.0</modelVersion>
  <groupId>local.raycaster</groupId>
  <artifactId>tools-deps-bootstrap</artifactId>
  <version>0</version>
  <dependencies>
    <dependency>
      <groupId>org.clojure</groupId>
      <artifactId>tools.deps</artifactId>
      <version>0.31.1646</version>
    </dependency>
  </dependencies>
</project>
