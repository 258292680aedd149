<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<!-- Protégé import catalog: resolves the physplan ontology IRIs to the files in this folder, so
     paper-domain.ttl (and a scenario copied next to it) opens offline. physplan itself never
     reads this file; it resolves the same IRIs from its package data. -->
<catalog prefer="public" xmlns="urn:oasis:names:tc:entity:xmlns:xml:catalog">
    <uri name="https://w3id.org/physplan/onto" uri="physplan.ttl"/>
    <uri name="https://w3id.org/physplan/paper-domain" uri="paper-domain.ttl"/>
    <uri name="https://w3id.org/physplan/shapes" uri="shapes.ttl"/>
</catalog>
