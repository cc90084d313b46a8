<ServerManagerConfiguration>
  <!-- The "Monte-Carlo Isosurfaces" representation (Documentation/ParaView.md): ParaView's
       volume representation of image data with vtkMCVolumeMapper swapped in. -->
  <ProxyGroup name="representations">
    <RepresentationProxy name="MCVolumeRepresentation"
                         class="vtkMCVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UniformGridVolumeRepresentation">
      <Documentation>
        Renders isosurfaces of image data with MCVolume's Monte-Carlo passes (beauty, ambient
        occlusion, subsurface scattering, composite). Every render of the view adds one
        progressive iteration; any change restarts the accumulation.
      </Documentation>

      <IntVectorProperty name="MCIterations" command="GetIterations" information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>Iterations accumulated since the last change.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="MCLastFrameInteractive" command="GetLastFrameInteractive"
                         information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>Whether the last render was an interactive frame.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MCLastFrameTime" command="GetLastFrameTime"
                            information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>Seconds the last render of the surfaces took.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="MCRefineIterations" label="Refine Iterations"
                         command="SetRefineIterations" number_of_elements="1" default_values="256">
        <IntRangeDomain name="range" min="0" max="65536" />
        <Documentation>In ParaView's application the view keeps refining while it is idle until
          this many iterations (0: only when the view renders for another reason). Scripts
          refine with each Render().</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="MCIsovalues" label="Isovalues"
                            command="SetIsovalue" repeat_command="1" use_index="1"
                            number_of_elements_per_command="1"
                            set_number_command="SetNumberOfIsovalues"
                            number_of_elements="1" default_values="500">
        <Documentation>One to four isovalues, in the data's units.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MCMaterials" label="Materials"
                         command="SetMaterialPreset" repeat_command="1" use_index="1"
                         number_of_elements_per_command="1"
                         number_of_elements="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Skin" />
          <Entry value="1" text="Bone" />
        </EnumerationDomain>
        <Documentation>Each isosurface's material preset (translucent skin or opaque bone);
          without one the first of several surfaces is skin, the others bone.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MCColors" label="Colors"
                            command="SetMaterialColor" repeat_command="1" use_index="1"
                            number_of_elements_per_command="3"
                            number_of_elements="0">
        <Documentation>Each isosurface's diffuse colour (r g b in [0, 1]), over its preset's.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="MCEnvironment" label="Environment"
                         command="SetEnvironmentSource" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Sky" />
          <Entry value="1" text="Constant colour" />
          <Entry value="2" text="Light probe file" />
        </EnumerationDomain>
      </IntVectorProperty>
      <StringVectorProperty name="MCEnvironmentFile" label="Light Probe"
                            command="SetEnvironmentFileName" number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Documentation>An equirectangular .hdr or .exr, or a cube map's six faces.</Documentation>
        <Hints>
          <FileChooser extensions="hdr exr" file_description="HDR light probes" />
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="MCEnvironment" value="2" />
        </Hints>
      </StringVectorProperty>
      <DoubleVectorProperty name="MCEnvironmentColor" label="Environment Colour"
                            command="SetEnvironmentColor" number_of_elements="3" default_values="1 1 1">
        <DoubleRangeDomain name="range" min="0 0 0" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="MCEnvironment" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MCEnvironmentRotation" label="Environment Rotation"
                            command="SetEnvironmentRotation" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="-180" max="180" />
        <Documentation>Rotation of the environment about the up axis, in degrees.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MCEnvironmentIntensity" label="Environment Intensity"
                            command="SetEnvironmentIntensity" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" max="10" />
      </DoubleVectorProperty>

      <IntVectorProperty name="MCShowEnvironment" label="Show Environment"
                         command="SetShowEnvironment" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>Show the environment behind the surfaces, in place of the view's
        background (the environment lights them either way).</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="MCPreset" label="Quality Preset"
                         command="SetPreset" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Preview" />
          <Entry value="1" text="Final" />
        </EnumerationDomain>
        <Documentation>Sample counts of the paper's Table 1.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MCAmbientOcclusion" label="Ambient Occlusion"
                         command="SetAmbientOcclusion" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <IntVectorProperty name="MCSubsurfaceScattering" label="Subsurface Scattering"
                         command="SetSubsurfaceScattering" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="Accurate" />
          <Entry value="2" text="Fast" />
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="MCSamplingStrategy" label="Sampling"
                         command="SetSamplingStrategy" number_of_elements="1" default_values="3"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Paper" />
          <Entry value="1" text="BSDF" />
          <Entry value="2" text="Environment" />
          <Entry value="3" text="Multiple importance" />
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="MCSamplingSequence" label="Sequence"
                         command="SetSamplingSequence" number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Random" />
          <Entry value="1" text="Sobol" />
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="MCAdaptiveSampling" label="Adaptive Sampling"
                         command="SetAdaptiveSampling" number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
      </IntVectorProperty>

      <IntVectorProperty name="MCDisplayLayer" label="Layer Shown"
                         command="SetDisplayLayer" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Composite" />
          <Entry value="1" text="Beauty" />
          <Entry value="2" text="Ambient occlusion" />
          <Entry value="3" text="Subsurface scattering" />
          <Entry value="4" text="Normal" />
        </EnumerationDomain>
      </IntVectorProperty>

      <StringVectorProperty name="MCLayersFileName" label="Layers File"
                            command="SetLayersFileName" number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Hints>
          <FileChooser extensions="exr" file_description="OpenEXR layers" />
        </Hints>
      </StringVectorProperty>
      <IntVectorProperty name="MCExportIterations" label="Export Iterations"
                         command="SetExportIterations" number_of_elements="1" default_values="16">
        <IntRangeDomain name="range" min="1" max="4096" />
      </IntVectorProperty>
      <Property name="MCExportLayers" label="Export Layers" command="ExportLayers">
        <Documentation>Renders Export Iterations of the view's camera and writes every layer to
          the Layers File.</Documentation>
      </Property>
    </RepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <RepresentationType subproxy="MCVolumeRepresentation" text="Monte-Carlo Isosurfaces" />
      <SubProxy>
        <Proxy name="MCVolumeRepresentation" proxygroup="representations"
               proxyname="MCVolumeRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Monte-Carlo Isosurfaces">
            <Property name="MCIsovalues" />
            <Property name="MCMaterials" />
            <Property name="MCColors" />
            <Property name="MCDisplayLayer" />
            <Property name="MCIterations" />
            <Property name="MCLastFrameInteractive" />
            <Property name="MCLastFrameTime" />
            <Property name="MCRefineIterations" />
          </PropertyGroup>
          <PropertyGroup label="Monte-Carlo Environment">
            <Property name="MCEnvironment" />
            <Property name="MCEnvironmentFile" />
            <Property name="MCEnvironmentColor" />
            <Property name="MCEnvironmentRotation" />
            <Property name="MCEnvironmentIntensity" />
            <Property name="MCShowEnvironment" />
          </PropertyGroup>
          <PropertyGroup label="Monte-Carlo Sampling">
            <Property name="MCPreset" />
            <Property name="MCAmbientOcclusion" />
            <Property name="MCSubsurfaceScattering" />
            <Property name="MCSamplingStrategy" />
            <Property name="MCSamplingSequence" />
            <Property name="MCAdaptiveSampling" />
          </PropertyGroup>
          <PropertyGroup label="Monte-Carlo Layers">
            <Property name="MCLayersFileName" />
            <Property name="MCExportIterations" />
            <Property name="MCExportLayers" />
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
