<?xml version="1.0"?>
<!-- XML catalog: lets xmllint find the Roombots Studio DTD for files saved anywhere.
     Use: set XML_CATALOG_FILES to this file and run xmllint with its valid option. -->
<catalog xmlns="urn:oasis:names:tc:entity:xmlns:xml:catalog">
  <public publicId="-//Roombots Studio//DTD Roombot Config 1//EN" uri="roombot_config.dtd"/>
  <system systemId="roombot_config.dtd" uri="roombot_config.dtd"/>
</catalog>
