<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="zh_CN">
<context>
    <name>xtas::AnnotationEditor</name>
    <message>
        <source>Relabel segment %1 as %2</source>
        <translation>将片段 %1 重新标注为 %2</translation>
    </message>
    <message>
        <source>Move boundary to frame %1</source>
        <translation>将边界移至第 %1 帧</translation>
    </message>
    <message>
        <source>Split at frame %1</source>
        <translation>在第 %1 帧处拆分</translation>
    </message>
    <message>
        <source>Merge segment %1 with the next</source>
        <translation>将片段 %1 与下一个合并</translation>
    </message>
    <message>
        <source>Merge segment %1 with the previous</source>
        <translation>将片段 %1 与上一个合并</translation>
    </message>
    <message>
        <source>Delete segment %1</source>
        <translation>删除片段 %1</translation>
    </message>
    <message>
        <source>%1: the segments do not tile the stream: %2</source>
        <translation>%1：片段未完整无重叠地覆盖流：%2</translation>
    </message>
    <message>
        <source>%1 is for stream %2 with %3 frames, not %4 with %5 frames</source>
        <translation>%1 属于流 %2（%3 帧），而非 %4（%5 帧）</translation>
    </message>
    <message>
        <source>%1: %2 frames, but stream %3 has %4</source>
        <translation>%1：%2 帧，但流 %3 有 %4 帧</translation>
    </message>
    <message>
        <source>Import %1</source>
        <translation>导入 %1</translation>
    </message>
    <message>
        <source>%1: there is no class %2 (the vocabulary has %3)</source>
        <translation>%1：没有类别 %2（词汇表共有 %3 个）</translation>
    </message>
    <message>
        <source>Mark %1 in progress</source>
        <translation>将 %1 标记为进行中</translation>
    </message>
    <message>
        <source>Mark %1 done</source>
        <translation>将 %1 标记为完成</translation>
    </message>
    <message>
        <source>Approve %1</source>
        <translation>批准 %1</translation>
    </message>
</context>
<context>
    <name>xtas::AnnotationWorkspace</name>
    <message>
        <source>%1: no stream named %2</source>
        <translation>%1：没有名为 %2 的流</translation>
    </message>
    <message>
        <source>%1: stream %2 has neither labels nor a declared frame count to annotate</source>
        <translation>%1：流 %2 既没有标签，也没有声明可供标注的帧数</translation>
    </message>
    <message>
        <source>%1: %2 frames, but the dataset declares %3 for stream %4</source>
        <translation>%1：%2 帧，但数据集为流 %4 声明了 %3 帧</translation>
    </message>
    <message>
        <source>%1: stream %2 has no label file</source>
        <translation>%1:流 %2 没有标签文件</translation>
    </message>
    <message>
        <source>%1: no frames to start from</source>
        <translation>%1:没有可作为起点的帧</translation>
    </message>
    <message>
        <source>%1: the annotation of %2 is open already</source>
        <translation>%1:%2 的标注已打开</translation>
    </message>
</context>
<context>
    <name>xtas::DatasetTreeModel</name>
    <message>
        <source>Name</source>
        <translation>名称</translation>
    </message>
    <message>
        <source>Frames</source>
        <translation>帧数</translation>
    </message>
    <message>
        <source>Annotation</source>
        <translation>标注</translation>
    </message>
    <message>
        <source>not annotated</source>
        <translation>未标注</translation>
    </message>
    <message>
        <source>ground truth</source>
        <translation>真值</translation>
    </message>
    <message>
        <source>draft</source>
        <translation>草稿</translation>
    </message>
    <message>
        <source>(no split)</source>
        <translation>（无划分）</translation>
    </message>
    <message>
        <source>Hand demonstrations</source>
        <translation>人手演示</translation>
    </message>
    <message>
        <source>Robot demonstrations</source>
        <translation>机器人演示</translation>
    </message>
    <message>
        <source>%1 of %2 views annotated</source>
        <translation>已标注 %1/%2 个视角</translation>
    </message>
    <message>
        <source>%1, modified</source>
        <translation>%1，已修改</translation>
    </message>
    <message>
        <source>done</source>
        <translation>完成</translation>
    </message>
    <message>
        <source>approved</source>
        <translation>已批准</translation>
    </message>
</context>
<context>
    <name>xtas::FineTuneDialog</name>
    <message>
        <source>Fine-tune a Model</source>
        <translation>微调模型</translation>
    </message>
    <message>
        <source>(none: train from scratch)</source>
        <translation>（无：从头训练）</translation>
    </message>
    <message>
        <source>Browse...</source>
        <translation>浏览...</translation>
    </message>
    <message>
        <source>Source Model Bundle</source>
        <translation>源模型包</translation>
    </message>
    <message>
        <source>robot</source>
        <translation>机器人</translation>
    </message>
    <message>
        <source>hand</source>
        <translation>人手</translation>
    </message>
    <message>
        <source>(no validation)</source>
        <translation>（不验证）</translation>
    </message>
    <message>
        <source>Source bundle</source>
        <translation>源模型包</translation>
    </message>
    <message>
        <source>Domain</source>
        <translation>领域</translation>
    </message>
    <message>
        <source>Training split</source>
        <translation>训练划分</translation>
    </message>
    <message>
        <source>Validation split</source>
        <translation>验证划分</translation>
    </message>
    <message>
        <source>Epochs</source>
        <translation>轮次</translation>
    </message>
    <message>
        <source>Seed</source>
        <translation>随机种子</translation>
    </message>
    <message>
        <source>Output bundle</source>
        <translation>输出模型包</translation>
    </message>
    <message>
        <source>Start</source>
        <translation>开始</translation>
    </message>
    <message>
        <source>Cannot start</source>
        <translation>无法开始</translation>
    </message>
    <message>
        <source>The run is `xtas train` in the background; its curves and log are in the Jobs panel.</source>
        <translation>训练以 `xtas train` 在后台运行；曲线和日志见“任务”面板。</translation>
    </message>
    <message>
        <source>The dataset has no %1 split to train on.</source>
        <translation>数据集中没有可用于训练的 %1 划分。</translation>
    </message>
    <message>
        <source>%1 is not a model bundle (no model.json).</source>
        <translation>%1 不是模型包（缺少 model.json）。</translation>
    </message>
    <message>
        <source>Choose an output folder.</source>
        <translation>请选择输出文件夹。</translation>
    </message>
    <message>
        <source>%1 already holds a model; choose another output folder.</source>
        <translation>%1 中已有模型；请选择其他输出文件夹。</translation>
    </message>
    <message>
        <source>(do not calibrate)</source>
        <translation>(不校准)</translation>
    </message>
    <message>
        <source>Calibrate on</source>
        <translation>校准使用</translation>
    </message>
    <message>
        <source>The validation split is the training split; choose another one (or none).</source>
        <translation>验证子集与训练子集相同;请选择其他子集(或不选)。</translation>
    </message>
    <message>
        <source>Calibrating on the training split would make the prediction sets too small; choose another split.</source>
        <translation>在训练子集上校准会使预测集过小;请选择其他子集。</translation>
    </message>
    <message>
        <source>torch (default)</source>
        <translation>torch（默认）</translation>
    </message>
    <message>
        <source>as the source bundle</source>
        <translation>与源模型包相同</translation>
    </message>
    <message>
        <source>torch</source>
        <translation>torch</translation>
    </message>
    <message>
        <source>fast (cheaper on CPU)</source>
        <translation>fast（在 CPU 上更省）</translation>
    </message>
    <message>
        <source>How training draws its dropout masks: torch&apos;s, or fast 16-bit draws that make training on a CPU faster (README, Benchmarks)</source>
        <translation>训练如何抽取 dropout 掩码：torch 的方式，或更快的 16 位抽取，可加快 CPU 上的训练（README，Benchmarks）</translation>
    </message>
    <message>
        <source>Dropout masks</source>
        <translation>Dropout 掩码</translation>
    </message>
</context>
<context>
    <name>xtas::InspectorPanel</name>
    <message>
        <source>Inspector</source>
        <translation>检查器</translation>
    </message>
    <message>
        <source>Ground-truth segments</source>
        <translation>真值片段</translation>
    </message>
</context>
<context>
    <name>xtas::Job</name>
    <message>
        <source>queued</source>
        <translation>排队中</translation>
    </message>
    <message>
        <source>running</source>
        <translation>运行中</translation>
    </message>
    <message>
        <source>done</source>
        <translation>已完成</translation>
    </message>
    <message>
        <source>failed</source>
        <translation>失败</translation>
    </message>
    <message>
        <source>cancelled</source>
        <translation>已取消</translation>
    </message>
    <message>
        <source>starting</source>
        <translation>启动中</translation>
    </message>
</context>
<context>
    <name>xtas::JobsPanel</name>
    <message>
        <source>Cancel Job</source>
        <translation>取消任务</translation>
    </message>
    <message>
        <source>Clear Finished</source>
        <translation>清除已完成</translation>
    </message>
    <message>
        <source>Jobs</source>
        <translation>任务</translation>
    </message>
    <message>
        <source>Job log</source>
        <translation>任务日志</translation>
    </message>
</context>
<context>
    <name>xtas::LabelPalette</name>
    <message>
        <source>Relabel Segment</source>
        <translation>重新标注片段</translation>
    </message>
    <message>
        <source>Type to search labels (name or number)</source>
        <translation>输入以搜索标签（名称或编号）</translation>
    </message>
    <message>
        <source>    (unlabelled)</source>
        <translation>    （未标注）</translation>
    </message>
    <message>
        <source>unlabelled none clear</source>
        <translation>未标注 无 清除 unlabelled none clear</translation>
    </message>
</context>
<context>
    <name>xtas::MainWindow</name>
    <message>
        <source>XTAS Workbench</source>
        <translation>XTAS Workbench</translation>
    </message>
    <message>
        <source>Dataset browser</source>
        <translation>数据集浏览器</translation>
    </message>
    <message>
        <source>Stream details</source>
        <translation>流详情</translation>
    </message>
    <message>
        <source>Position</source>
        <translation>位置</translation>
    </message>
    <message>
        <source>Playback speed ([ slower, ] faster)</source>
        <translation>播放速度（[ 减慢，] 加快）</translation>
    </message>
    <message>
        <source>Inspector</source>
        <translation>检查器</translation>
    </message>
    <message>
        <source>Review</source>
        <translation>审核</translation>
    </message>
    <message>
        <source>Play</source>
        <translation>播放</translation>
    </message>
    <message>
        <source>|&lt; Segment</source>
        <translation>|&lt; 片段</translation>
    </message>
    <message>
        <source>&lt; Frame</source>
        <translation>&lt; 帧</translation>
    </message>
    <message>
        <source>Frame &gt;</source>
        <translation>帧 &gt;</translation>
    </message>
    <message>
        <source>Segment &gt;|</source>
        <translation>片段 &gt;|</translation>
    </message>
    <message>
        <source>Loop</source>
        <translation>循环</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>暂停</translation>
    </message>
    <message>
        <source>Cannot open the dataset</source>
        <translation>无法打开数据集</translation>
    </message>
    <message>
        <source>Open another dataset</source>
        <translation>打开其他数据集</translation>
    </message>
    <message>
        <source>%1[*] - XTAS Workbench</source>
        <translation>%1[*] - XTAS Workbench</translation>
    </message>
    <message>
        <source>%1 demonstrations, %2 streams, %3 classes</source>
        <translation>%1 个演示，%2 个流，%3 个类别</translation>
    </message>
    <message>
        <source>Select a stream in the dataset browser.</source>
        <translation>请在数据集浏览器中选择一个流。</translation>
    </message>
    <message>
        <source>Predictions for %1 streams loaded from %2</source>
        <translation>已从 %2 加载 %1 个流的预测</translation>
    </message>
    <message>
        <source>Some predictions were not loaded</source>
        <translation>部分预测未能加载</translation>
    </message>
    <message>
        <source>Cannot load the VLM suggestions</source>
        <translation>无法加载 VLM 建议</translation>
    </message>
    <message>
        <source>(none)</source>
        <translation>（无）</translation>
    </message>
    <message>
        <source>Demonstration</source>
        <translation>演示</translation>
    </message>
    <message>
        <source>hand</source>
        <translation>人手</translation>
    </message>
    <message>
        <source>robot</source>
        <translation>机器人</translation>
    </message>
    <message>
        <source>View</source>
        <translation>视角</translation>
    </message>
    <message>
        <source>single</source>
        <translation>单一</translation>
    </message>
    <message>
        <source>Splits</source>
        <translation>划分</translation>
    </message>
    <message>
        <source>Frames</source>
        <translation>帧数</translation>
    </message>
    <message>
        <source>unknown</source>
        <translation>未知</translation>
    </message>
    <message>
        <source>Frame rate</source>
        <translation>帧率</translation>
    </message>
    <message>
        <source>Frame offset</source>
        <translation>帧偏移</translation>
    </message>
    <message>
        <source>Video</source>
        <translation>视频</translation>
    </message>
    <message>
        <source>Features</source>
        <translation>特征</translation>
    </message>
    <message>
        <source>Labels</source>
        <translation>标签</translation>
    </message>
    <message>
        <source>Annotation</source>
        <translation>标注</translation>
    </message>
    <message>
        <source>Ground truth</source>
        <translation>真值</translation>
    </message>
    <message>
        <source>Ground truth (%1)</source>
        <translation>真值（%1）</translation>
    </message>
    <message>
        <source>Prediction (%1)</source>
        <translation>预测（%1）</translation>
    </message>
    <message>
        <source>Confidence</source>
        <translation>置信度</translation>
    </message>
    <message>
        <source>Set size</source>
        <translation>集合大小</translation>
    </message>
    <message>
        <source>&lt;b&gt;Set size %1&lt;/b&gt; at frame %2&lt;br&gt;%3</source>
        <translation>&lt;b&gt;集合大小 %1&lt;/b&gt;，第 %2 帧&lt;br&gt;%3</translation>
    </message>
    <message>
        <source>Flagged</source>
        <translation>已标记</translation>
    </message>
    <message>
        <source>confidence %1</source>
        <translation>置信度 %1</translation>
    </message>
    <message>
        <source>short</source>
        <translation>过短</translation>
    </message>
    <message>
        <source>VLM suggestions</source>
        <translation>VLM 建议</translation>
    </message>
    <message>
        <source>%1%2</source>
        <translation>%1%2</translation>
    </message>
    <message>
        <source> (accepted)</source>
        <translation>（已接受）</translation>
    </message>
    <message>
        <source>no answer: %1</source>
        <translation>无回答：%1</translation>
    </message>
    <message>
        <source>frame %1 / %2   %3   %4</source>
        <translation>帧 %1 / %2   %3   %4</translation>
    </message>
    <message>
        <source>&lt;b&gt;Frame %1&lt;/b&gt; (%2)</source>
        <translation>&lt;b&gt;第 %1 帧&lt;/b&gt;（%2）</translation>
    </message>
    <message>
        <source> by %1</source>
        <translation>（%1）</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Prediction (%1)&lt;/b&gt;: %2</source>
        <translation>&lt;p&gt;&lt;b&gt;预测（%1）&lt;/b&gt;：%2</translation>
    </message>
    <message>
        <source>, confidence %1</source>
        <translation>，置信度 %1</translation>
    </message>
    <message>
        <source>&lt;br&gt;prediction set (%1):</source>
        <translation>&lt;br&gt;预测集（%1）：</translation>
    </message>
    <message>
        <source>Quit</source>
        <translation>退出</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>文件(&amp;F)</translation>
    </message>
    <message>
        <source>&amp;Open Dataset...</source>
        <translation>打开数据集(&amp;O)...</translation>
    </message>
    <message>
        <source>Open &amp;Sample</source>
        <translation>打开示例(&amp;S)</translation>
    </message>
    <message>
        <source>Load &amp;Predictions...</source>
        <translation>加载预测(&amp;P)...</translation>
    </message>
    <message>
        <source>Prediction Folder (xtas predict --out)</source>
        <translation>预测文件夹（xtas predict --out）</translation>
    </message>
    <message>
        <source>Load &amp;VLM Suggestions...</source>
        <translation>加载 VLM 建议(&amp;V)...</translation>
    </message>
    <message>
        <source>VLM Suggestions (xtas vlm --out)</source>
        <translation>VLM 建议（xtas vlm --out）</translation>
    </message>
    <message>
        <source>suggestions.json (*.json)</source>
        <translation>suggestions.json (*.json)</translation>
    </message>
    <message>
        <source>&amp;Save Annotation</source>
        <translation>保存标注(&amp;S)</translation>
    </message>
    <message>
        <source>Save &amp;All Annotations</source>
        <translation>保存全部标注(&amp;A)</translation>
    </message>
    <message>
        <source>&amp;Import Ground Truth...</source>
        <translation>导入真值(&amp;I)...</translation>
    </message>
    <message>
        <source>&amp;Export Ground Truth...</source>
        <translation>导出真值(&amp;E)...</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>退出(&amp;Q)</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>编辑(&amp;E)</translation>
    </message>
    <message>
        <source>&amp;Undo</source>
        <translation>撤销(&amp;U)</translation>
    </message>
    <message>
        <source>&amp;Redo</source>
        <translation>重做(&amp;R)</translation>
    </message>
    <message>
        <source>Re&amp;label Segment...</source>
        <translation>重新标注片段(&amp;L)...</translation>
    </message>
    <message>
        <source>&amp;Split at Playhead</source>
        <translation>在播放头处拆分(&amp;S)</translation>
    </message>
    <message>
        <source>&amp;Merge with Next</source>
        <translation>与下一个合并(&amp;M)</translation>
    </message>
    <message>
        <source>Merge with &amp;Previous</source>
        <translation>与上一个合并(&amp;P)</translation>
    </message>
    <message>
        <source>&amp;Delete Segment</source>
        <translation>删除片段(&amp;D)</translation>
    </message>
    <message>
        <source>Label %1</source>
        <translation>标签 %1</translation>
    </message>
    <message>
        <source>&amp;Playback</source>
        <translation>播放(&amp;P)</translation>
    </message>
    <message>
        <source>&amp;Loop Segment</source>
        <translation>循环片段(&amp;L)</translation>
    </message>
    <message>
        <source>Next Frame</source>
        <translation>下一帧</translation>
    </message>
    <message>
        <source>Previous Frame</source>
        <translation>上一帧</translation>
    </message>
    <message>
        <source>10 Frames Forward</source>
        <translation>前进 10 帧</translation>
    </message>
    <message>
        <source>10 Frames Back</source>
        <translation>后退 10 帧</translation>
    </message>
    <message>
        <source>Segment Start</source>
        <translation>片段起点</translation>
    </message>
    <message>
        <source>Segment End</source>
        <translation>片段终点</translation>
    </message>
    <message>
        <source>Next Segment</source>
        <translation>下一片段</translation>
    </message>
    <message>
        <source>Previous Segment</source>
        <translation>上一片段</translation>
    </message>
    <message>
        <source>Faster</source>
        <translation>加快</translation>
    </message>
    <message>
        <source>Slower</source>
        <translation>减慢</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>视图(&amp;V)</translation>
    </message>
    <message>
        <source>Zoom &amp;In</source>
        <translation>放大(&amp;I)</translation>
    </message>
    <message>
        <source>Zoom &amp;Out</source>
        <translation>缩小(&amp;O)</translation>
    </message>
    <message>
        <source>&amp;Fit Timeline</source>
        <translation>时间轴适应窗口(&amp;F)</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>帮助(&amp;H)</translation>
    </message>
    <message>
        <source>&amp;Keyboard Shortcuts</source>
        <translation>键盘快捷键(&amp;K)</translation>
    </message>
    <message>
        <source>&lt;tr&gt;&lt;td&gt;0-9&lt;/td&gt;&lt;td&gt;Relabel the segment by class number (two digits typed quickly: 10-21)&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</source>
        <translation>&lt;tr&gt;&lt;td&gt;0-9&lt;/td&gt;&lt;td&gt;按类别编号重新标注片段（快速输入两位数字：10-21）&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</translation>
    </message>
    <message>
        <source>Keyboard Shortcuts</source>
        <translation>键盘快捷键</translation>
    </message>
    <message>
        <source>&amp;About XTAS Workbench</source>
        <translation>关于 XTAS Workbench(&amp;A)</translation>
    </message>
    <message>
        <source>About XTAS Workbench</source>
        <translation>关于 XTAS Workbench</translation>
    </message>
    <message>
        <source>XTAS Workbench %1
Uncertainty-aware action segmentation of assembly demonstrations.</source>
        <translation>XTAS Workbench %1
面向装配演示的不确定性感知动作分割。</translation>
    </message>
    <message>
        <source>Open Dataset Folder</source>
        <translation>打开数据集文件夹</translation>
    </message>
    <message>
        <source>There is no class %1 (the vocabulary has %2)</source>
        <translation>不存在类别 %1（词表共 %2 个类别）</translation>
    </message>
    <message>
        <source>Playback speed %1x</source>
        <translation>播放速度 %1x</translation>
    </message>
    <message>
        <source>Not saved</source>
        <translation>未保存</translation>
    </message>
    <message>
        <source>Saved %1</source>
        <translation>已保存 %1</translation>
    </message>
    <message>
        <source>Some annotations were not saved</source>
        <translation>部分标注未能保存</translation>
    </message>
    <message numerus="yes">
        <source>Saved %n annotation(s)</source>
        <translation>
            <numerusform>已保存 %n 个标注</numerusform>
        </translation>
    </message>
    <message>
        <source>Export Ground Truth</source>
        <translation>导出真值</translation>
    </message>
    <message>
        <source>Label files (*.txt)</source>
        <translation>标签文件 (*.txt)</translation>
    </message>
    <message>
        <source>Not exported</source>
        <translation>未导出</translation>
    </message>
    <message>
        <source>Exported %1</source>
        <translation>已导出 %1</translation>
    </message>
    <message>
        <source>Import Ground Truth</source>
        <translation>导入真值</translation>
    </message>
    <message>
        <source>Unsaved annotation changes in: %1.
Save them?</source>
        <translation>以下标注有未保存的更改：%1。
是否保存？</translation>
    </message>
    <message>
        <source>Recover unsaved changes</source>
        <translation>恢复未保存的更改</translation>
    </message>
    <message>
        <source>Recover autosaved changes</source>
        <translation>恢复自动保存的更改</translation>
    </message>
    <message>
        <source>Autosave failed: %1</source>
        <translation>自动保存失败：%1</translation>
    </message>
    <message>
        <source>Jobs</source>
        <translation>任务</translation>
    </message>
    <message>
        <source>Jobs (%1)</source>
        <translation>任务 (%1)</translation>
    </message>
    <message>
        <source>&amp;Model</source>
        <translation>模型(&amp;M)</translation>
    </message>
    <message>
        <source>&amp;Choose Model Bundle...</source>
        <translation>选择模型包(&amp;C)...</translation>
    </message>
    <message>
        <source>Model Bundle (model.json + model.pt)</source>
        <translation>模型包（model.json + model.pt）</translation>
    </message>
    <message>
        <source>Run Inference on &amp;Stream</source>
        <translation>对流运行推理(&amp;S)</translation>
    </message>
    <message>
        <source>Run Inference on &amp;Demonstration</source>
        <translation>对演示运行推理(&amp;D)</translation>
    </message>
    <message>
        <source>Run Inference on S&amp;plit</source>
        <translation>对划分运行推理(&amp;P)</translation>
    </message>
    <message>
        <source>&amp;Fine-tune...</source>
        <translation>微调(&amp;F)...</translation>
    </message>
    <message>
        <source>&amp;Extract Features...</source>
        <translation>提取特征(&amp;E)...</translation>
    </message>
    <message>
        <source>Show &amp;Jobs</source>
        <translation>显示任务(&amp;J)</translation>
    </message>
    <message>
        <source>&amp;Settings...</source>
        <translation>设置(&amp;S)...</translation>
    </message>
    <message>
        <source>%1 failed: %2</source>
        <translation>%1 失败：%2</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1：%2</translation>
    </message>
    <message>
        <source>The language changes when the workbench is started again.</source>
        <translation>语言将在下次启动工作台时更改。</translation>
    </message>
    <message>
        <source>Model: %1</source>
        <translation>模型：%1</translation>
    </message>
    <message>
        <source>%1 (%2 of %3)</source>
        <translation>%1（%2/%3）</translation>
    </message>
    <message>
        <source>Choose a model bundle first (Model &gt; Choose Model Bundle)</source>
        <translation>请先选择模型包（模型 &gt; 选择模型包）</translation>
    </message>
    <message>
        <source>Inference on %1</source>
        <translation>对 %1 推理</translation>
    </message>
    <message numerus="yes">
        <source>Inference on %n streams</source>
        <translation>
            <numerusform>对 %n 个流推理</numerusform>
        </translation>
    </message>
    <message>
        <source>%1: done (%2)</source>
        <translation>%1：已完成（%2）</translation>
    </message>
    <message>
        <source>Fine-tune %1</source>
        <translation>微调 %1</translation>
    </message>
    <message>
        <source>Fine-tuning finished</source>
        <translation>微调完成</translation>
    </message>
    <message>
        <source>X3D-M Backbone (TorchScript, see README: tools/export_x3d.py)</source>
        <translation>X3D-M 骨干网络（TorchScript，见 README：tools/export_x3d.py）</translation>
    </message>
    <message>
        <source>TorchScript (*.pt)</source>
        <translation>TorchScript (*.pt)</translation>
    </message>
    <message>
        <source>Extract features</source>
        <translation>提取特征</translation>
    </message>
    <message>
        <source>Jobs are running</source>
        <translation>任务正在运行</translation>
    </message>
    <message>
        <source>%1 still running or queued:
%2

Cancel them and quit? (A cancelled training run keeps its last epoch.)</source>
        <translation>%1 个任务仍在运行或排队：
%2

取消这些任务并退出吗？（已取消的训练会保留最后一个轮次。）</translation>
    </message>
    <message>
        <source>No pending VLM suggestions in the queue.</source>
        <translation>审核队列中没有待处理的 VLM 建议。</translation>
    </message>
    <message>
        <source>Accept All</source>
        <translation>全部接受</translation>
    </message>
    <message>
        <source>The %1 rule keeps %2 of %3 pending suggestions.
%4

Write them into the ground truth?</source>
        <translation>%1 规则保留了 %3 条待处理建议中的 %2 条。
%4

是否写入真值？</translation>
    </message>
    <message>
        <source>edit-safe</source>
        <translation>edit-safe</translation>
    </message>
    <message>
        <source>set-safe</source>
        <translation>set-safe</translation>
    </message>
    <message>
        <source>none</source>
        <translation>无</translation>
    </message>
    <message>
        <source>Set the VLM endpoint first (Model &gt; Settings).</source>
        <translation>请先设置 VLM 端点（模型 &gt; 设置）。</translation>
    </message>
    <message>
        <source>Ask the VLM about %1</source>
        <translation>就 %1 询问 VLM</translation>
    </message>
    <message>
        <source>asking %1</source>
        <translation>正在询问 %1</translation>
    </message>
    <message numerus="yes">
        <source>The VLM answered %n question(s) about %1</source>
        <translation>
            <numerusform>VLM 已回答关于 %1 的 %n 个问题</numerusform>
        </translation>
    </message>
    <message>
        <source>Live</source>
        <translation>实时</translation>
    </message>
    <message>
        <source>Mistakes</source>
        <translation>错误</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; (score %2, raised at frame %3)&lt;br&gt;%4</source>
        <translation>&lt;b&gt;%1&lt;/b&gt;（得分 %2，在第 %3 帧报出）&lt;br&gt;%4</translation>
    </message>
    <message>
        <source>&amp;Learn Task Model</source>
        <translation>学习任务模型(&amp;L)</translation>
    </message>
    <message>
        <source>Cannot learn the task model</source>
        <translation>无法学习任务模型</translation>
    </message>
    <message>
        <source>Choose &amp;Task Model...</source>
        <translation>选择任务模型(&amp;T)...</translation>
    </message>
    <message>
        <source>Task Model</source>
        <translation>任务模型</translation>
    </message>
    <message>
        <source>Task models (*.json)</source>
        <translation>任务模型 (*.json)</translation>
    </message>
    <message>
        <source>Load &amp;Mistakes...</source>
        <translation>加载错误(&amp;M)...</translation>
    </message>
    <message>
        <source>Mistakes folder (xtas mistakes --out)</source>
        <translation>错误文件夹 (xtas mistakes --out)</translation>
    </message>
    <message>
        <source>&amp;Live</source>
        <translation>实时(&amp;L)</translation>
    </message>
    <message>
        <source>Live: the causal model&apos;s view up to the playhead, with the next action and alerts (Ctrl+L)</source>
        <translation>实时：因果模型到播放头为止的视图，附下一个动作和警报 (Ctrl+L)</translation>
    </message>
    <message>
        <source>Now / Next</source>
        <translation>当前 / 下一步</translation>
    </message>
    <message>
        <source>Cannot use the task model</source>
        <translation>无法使用任务模型</translation>
    </message>
    <message>
        <source>Task model %1: %2 steps from %3 correct demonstrations</source>
        <translation>任务模型 %1：%2 个步骤，来自 %3 个正确演示</translation>
    </message>
    <message>
        <source>Learn Task Model</source>
        <translation>学习任务模型</translation>
    </message>
    <message>
        <source>Replace %1?</source>
        <translation>替换 %1？</translation>
    </message>
    <message>
        <source>%1: no &lt;stream&gt;.mistakes.json of this dataset&apos;s streams</source>
        <translation>%1：没有本数据集各流的 &lt;stream&gt;.mistakes.json</translation>
    </message>
    <message>
        <source>Some mistakes were not loaded</source>
        <translation>部分错误未能加载</translation>
    </message>
    <message>
        <source>%1: its frames are not the stream&apos;s (&quot;frames&quot; must be &quot;stream&quot;)</source>
        <translation>%1：其帧不是该流的帧（&quot;frames&quot; 必须为 &quot;stream&quot;）</translation>
    </message>
    <message numerus="yes">
        <source>Mistakes of %n stream(s) loaded from %1</source>
        <translation>
            <numerusform>已从 %1 加载 %n 个流的错误</numerusform>
        </translation>
    </message>
    <message>
        <source>Live action</source>
        <translation>实时动作</translation>
    </message>
    <message>
        <source>Live confidence</source>
        <translation>实时置信度</translation>
    </message>
    <message>
        <source>Live mode needs a task model: Model &gt; Learn Task Model, or Choose Task Model.</source>
        <translation>实时模式需要任务模型：模型 &gt; 学习任务模型，或选择任务模型。</translation>
    </message>
    <message>
        <source>Live mode needs a causal model: %1 is not causal (its output at a frame uses later frames, so it cannot show what was known at the playhead) and the dataset&apos;s models/ holds none. Train one with `xtas train --causal`.</source>
        <translation>实时模式需要因果模型：%1 不是因果的（它在某帧的输出使用了之后的帧，因此无法显示播放头处已知的内容），且数据集的 models/ 中也没有。请用 `xtas train --causal` 训练一个。</translation>
    </message>
    <message>
        <source>no bundle is chosen, and it</source>
        <translation>尚未选择模型包，它</translation>
    </message>
    <message>
        <source>Turn on Live (Ctrl+L) to see the intention as it happens.</source>
        <translation>打开实时模式 (Ctrl+L) 以即时查看意图。</translation>
    </message>
    <message>
        <source>Live: the ground truth and everything after the playhead are hidden (Ctrl+L ends Live)</source>
        <translation>实时：真值及播放头之后的一切均已隐藏（Ctrl+L 结束实时模式）</translation>
    </message>
    <message>
        <source>Computing the live view of %1...</source>
        <translation>正在计算 %1 的实时视图...</translation>
    </message>
    <message>
        <source>Live view of %1</source>
        <translation>%1 的实时视图</translation>
    </message>
    <message>
        <source>running %1 frame by frame</source>
        <translation>逐帧运行 %1</translation>
    </message>
    <message>
        <source>Mistake span</source>
        <translation>错误区间</translation>
    </message>
    <message>
        <source>First frame</source>
        <translation>起始帧</translation>
    </message>
    <message>
        <source>End frame (exclusive)</source>
        <translation>结束帧（不含）</translation>
    </message>
    <message>
        <source>ELAN (*.eaf);;CSV (*.csv);;Label Studio (*.json)</source>
        <translation>ELAN (*.eaf);;CSV (*.csv);;Label Studio (*.json)</translation>
    </message>
    <message>
        <source>Export Annotation &amp;As...</source>
        <translation>导出标注为(&amp;A)...</translation>
    </message>
    <message>
        <source>Export Annotation (ELAN, CSV, Label Studio)</source>
        <translation>导出标注(ELAN、CSV、Label Studio)</translation>
    </message>
    <message>
        <source>Import Annotation &amp;From...</source>
        <translation>从文件导入标注(&amp;F)...</translation>
    </message>
    <message>
        <source>Import Annotation (ELAN, CSV, Label Studio)</source>
        <translation>导入标注(ELAN、CSV、Label Studio)</translation>
    </message>
    <message>
        <source>Annotation files (*.eaf *.csv *.json);;</source>
        <translation>标注文件 (*.eaf *.csv *.json);;</translation>
    </message>
    <message>
        <source>Not imported</source>
        <translation>未导入</translation>
    </message>
    <message>
        <source>%1 has no tier with times to import.</source>
        <translation>%1 没有带时间的层可导入。</translation>
    </message>
    <message>
        <source>Import Annotation</source>
        <translation>导入标注</translation>
    </message>
    <message>
        <source>Tier of %1:</source>
        <translation>%1 的层:</translation>
    </message>
    <message>
        <source>&amp;Compare with Annotations...</source>
        <translation>与其他标注比较(&amp;C)...</translation>
    </message>
    <message>
        <source>Another Annotator&apos;s Folder (label files or annotations/)</source>
        <translation>另一位标注者的文件夹(标签文件或 annotations/)</translation>
    </message>
    <message>
        <source>Close Comparison</source>
        <translation>关闭比较</translation>
    </message>
    <message>
        <source>Open a stream first.</source>
        <translation>请先打开一个流。</translation>
    </message>
    <message>
        <source>%1: unknown format; the file name must end in .eaf (ELAN), .csv or .json (Label Studio)</source>
        <translation>%1:未知格式;文件名必须以 .eaf(ELAN)、.csv 或 .json(Label Studio)结尾</translation>
    </message>
    <message>
        <source>Import %1</source>
        <translation>导入 %1</translation>
    </message>
    <message>
        <source>Imported %1: %2</source>
        <translation>已导入 %1:%2</translation>
    </message>
    <message>
        <source>unlabelled frames</source>
        <translation>未标注帧</translation>
    </message>
    <message>
        <source>%1: no label files or annotation documents</source>
        <translation>%1:没有标签文件或标注文档</translation>
    </message>
    <message>
        <source>Cannot compare</source>
        <translation>无法比较</translation>
    </message>
    <message numerus="yes">
        <source>Comparing with %1 (%n stream(s))</source>
        <translation>
            <numerusform>正在与 %1 比较(%n 个流)</numerusform>
        </translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Comparison&lt;/b&gt;: %1&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;比较&lt;/b&gt;:%1&lt;/p&gt;</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Comparison&lt;/b&gt;: %1 has %2 frames, this stream %3&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;比较&lt;/b&gt;:%1 有 %2 帧,此流有 %3 帧&lt;/p&gt;</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Agreement with %1&lt;/b&gt;: %2 frames are unlabelled here; the measures need every frame labelled&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;与 %1 的一致性&lt;/b&gt;:此处有 %2 帧未标注;指标需要每一帧都已标注&lt;/p&gt;</translation>
    </message>
    <message numerus="yes">
        <source>&lt;p&gt;&lt;b&gt;Agreement with %1&lt;/b&gt;: Acc %2, kappa %3, Edit %4, F1@50 %5&lt;br&gt;%n disagreeing span(s)&lt;/p&gt;</source>
        <translation>
            <numerusform>&lt;p&gt;&lt;b&gt;与 %1 的一致性&lt;/b&gt;:Acc %2,kappa %3,Edit %4,F1@50 %5&lt;br&gt;%n 个不一致区段&lt;/p&gt;</numerusform>
        </translation>
    </message>
    <message>
        <source>n/a</source>
        <translation>不适用</translation>
    </message>
    <message>
        <source>Compared (%1)</source>
        <translation>比较对象(%1)</translation>
    </message>
    <message>
        <source>Disagreement</source>
        <translation>不一致</translation>
    </message>
    <message>
        <source>&lt;b&gt;Frame %1&lt;/b&gt; of %2 (%3; demonstration frame %4)</source>
        <translation>&lt;b&gt;第 %1 帧&lt;/b&gt;,%2(%3;演示帧 %4)</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Ground truth&lt;/b&gt;: %1&lt;br&gt;segment %2 of %3, frames %4 to %5 (end excl.; %6 frames, %7 s)&lt;br&gt;%8%9&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;真值&lt;/b&gt;:%1&lt;br&gt;第 %2 段(共 %3 段),帧 %4 至 %5(不含结束帧;%6 帧,%7 秒)&lt;br&gt;%8%9&lt;/p&gt;</translation>
    </message>
    <message>
        <source>Model: %1 (not calibrated: no prediction sets or set sizes; calibrate it with xtas calibrate, or choose a calibration split when fine-tuning)</source>
        <translation>模型:%1(未校准:没有预测集或集合大小;请用 xtas calibrate 校准,或在微调时选择校准子集)</translation>
    </message>
    <message>
        <source>%1 is trained (not calibrated: no prediction sets). Use it for inference now?</source>
        <translation>%1 已训练(未校准:没有预测集)。现在用于推理吗?</translation>
    </message>
    <message>
        <source>Calibrate %1</source>
        <translation>校准 %1</translation>
    </message>
    <message>
        <source>%1 is trained and calibrated. Use it for inference now?</source>
        <translation>%1 已训练并校准。现在用于推理吗?</translation>
    </message>
    <message>
        <source>%1 is trained, but its calibration failed (see the Jobs panel): it has no prediction sets. Use it for inference now?</source>
        <translation>%1 已训练,但校准失败(见任务面板):没有预测集。现在用于推理吗?</translation>
    </message>
    <message>
        <source>Start from the readable part (%1 of %2 frames labelled)</source>
        <translation>从可读部分开始(%2 帧中已标注 %1 帧)</translation>
    </message>
    <message>
        <source>Start from the readable part of %1</source>
        <translation>从 %1 的可读部分开始</translation>
    </message>
    <message>
        <source>Start from the prediction</source>
        <translation>从预测开始</translation>
    </message>
    <message>
        <source>Start empty</source>
        <translation>从空白开始</translation>
    </message>
    <message>
        <source>The label file cannot be used</source>
        <translation>标签文件无法使用</translation>
    </message>
    <message>
        <source>%1

Start the annotation of %2 another way? The label file stays as it is; saving writes annotations/%2.json.</source>
        <translation>%1

以其他方式开始 %2 的标注吗?标签文件保持不变;保存时写入 annotations/%2.json。</translation>
    </message>
    <message>
        <source>Open &amp;Recent</source>
        <translation>最近打开(&amp;R)</translation>
    </message>
    <message>
        <source>Undone: %1</source>
        <translation>已撤销:%1</translation>
    </message>
    <message>
        <source>Redone: %1</source>
        <translation>已重做:%1</translation>
    </message>
    <message>
        <source>Could not reopen %1: %2</source>
        <translation>无法重新打开 %1:%2</translation>
    </message>
    <message>
        <source>Reopened %1 where you left it</source>
        <translation>已在上次停下的位置重新打开 %1</translation>
    </message>
    <message>
        <source>Space plays, S splits at the playhead, a digit relabels, Ctrl+S saves; every stream is in the browser on the left.</source>
        <translation>空格键播放,S 在播放头处分割,数字键重新标注,Ctrl+S 保存;所有流都在左侧浏览器中。</translation>
    </message>
    <message>
        <source>The folder no longer exists</source>
        <translation>该文件夹已不存在</translation>
    </message>
    <message>
        <source>Clear Recent Datasets</source>
        <translation>清除最近的数据集</translation>
    </message>
    <message>
        <source>Timeline position</source>
        <translation>时间轴位置</translation>
    </message>
    <message>
        <source>Unsaved changes to %1 were autosaved at %2 but never saved (the workbench closed unexpectedly).</source>
        <translation>%1 的未保存更改已于 %2 自动保存，但从未正式保存（工作台意外关闭）。</translation>
    </message>
    <message>
        <source>Recover</source>
        <translation>恢复</translation>
    </message>
    <message>
        <source>Discard</source>
        <translation>丢弃</translation>
    </message>
    <message>
        <source>Later</source>
        <translation>稍后</translation>
    </message>
    <message>
        <source>Active model</source>
        <translation>当前模型</translation>
    </message>
    <message>
        <source>No model</source>
        <translation>无模型</translation>
    </message>
    <message>
        <source>Choose a model bundle in the Model menu</source>
        <translation>请在“模型”菜单中选择模型包</translation>
    </message>
    <message>
        <source>Model: %1 (not calibrated)</source>
        <translation>模型:%1(未校准)</translation>
    </message>
    <message>
        <source>%1 still running or queued:
%2

They belong to this dataset. Cancel them? (A cancelled training run keeps its last epoch.)</source>
        <translation>%1 个任务仍在运行或排队：
%2

它们属于此数据集。要取消吗？（取消的训练会保留最后一个轮次。）</translation>
    </message>
    <message>
        <source>Closing once the cancelled jobs have ended...</source>
        <translation>取消的任务结束后即关闭...</translation>
    </message>
    <message numerus="yes">
        <source>Accepted %n suggestion(s)</source>
        <translation>
            <numerusform>已接受 %n 条建议</numerusform>
        </translation>
    </message>
    <message>
        <source>&amp;Approve Stream</source>
        <translation>批准流(&amp;A)</translation>
    </message>
    <message>
        <source>No annotation open to mark: select a stream first</source>
        <translation>没有可标记的标注：请先选择一个流</translation>
    </message>
    <message>
        <source>in progress</source>
        <translation>进行中</translation>
    </message>
    <message>
        <source>done</source>
        <translation>完成</translation>
    </message>
    <message>
        <source>approved</source>
        <translation>已批准</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Annotation&lt;/b&gt;: %1</source>
        <translation>&lt;p&gt;&lt;b&gt;标注&lt;/b&gt;：%1</translation>
    </message>
    <message>
        <source>Mark Stream Do&amp;ne</source>
        <translation>将流标记为完成(&amp;N)</translation>
    </message>
    <message>
        <source>Live model: %1</source>
        <translation>实时模型：%1</translation>
    </message>
    <message>
        <source>Live model: %1 (not calibrated)</source>
        <translation>实时模型：%1（未校准）</translation>
    </message>
    <message>
        <source>%1 runs Live (it is causal); %2 is the model for everything else</source>
        <translation>%1 用于实时模式（它是因果模型）；其余一切使用 %2</translation>
    </message>
    <message>
        <source>%1 — %2</source>
        <translation>%1 — %2</translation>
    </message>
    <message>
        <source>&amp;Messages...</source>
        <translation>消息(&amp;M)...</translation>
    </message>
</context>
<context>
    <name>xtas::NowNextPanel</name>
    <message>
        <source>Now and next</source>
        <translation>当前与下一步</translation>
    </message>
    <message>
        <source>Alerts</source>
        <translation>警报</translation>
    </message>
    <message>
        <source>&lt;b&gt;Alerts so far&lt;/b&gt;</source>
        <translation>&lt;b&gt;迄今为止的警报&lt;/b&gt;</translation>
    </message>
    <message>
        <source>Turn on Live (Ctrl+L) to see the intention as it happens.</source>
        <translation>打开实时模式 (Ctrl+L) 以即时查看意图。</translation>
    </message>
    <message numerus="yes">
        <source>and %n more</source>
        <translation>
            <numerusform>以及另外 %n 个</numerusform>
        </translation>
    </message>
    <message>
        <source>none</source>
        <translation>无</translation>
    </message>
    <message>
        <source>&lt;b&gt;Now&lt;/b&gt; (frame %1): &lt;b&gt;%2&lt;/b&gt;, confidence %3&lt;br&gt;set: %4&lt;br&gt;step: &lt;b&gt;%5&lt;/b&gt;</source>
        <translation>&lt;b&gt;当前&lt;/b&gt;（第 %1 帧）：&lt;b&gt;%2&lt;/b&gt;，置信度 %3&lt;br&gt;集合：%4&lt;br&gt;步骤：&lt;b&gt;%5&lt;/b&gt;</translation>
    </message>
    <message>
        <source>&lt;b&gt;Next&lt;/b&gt;: &lt;b&gt;%1&lt;/b&gt;, p %2, in about %3 s (%4 frames)&lt;br&gt;set: %5</source>
        <translation>&lt;b&gt;下一步&lt;/b&gt;：&lt;b&gt;%1&lt;/b&gt;，p %2，约 %3 秒后（%4 帧）&lt;br&gt;集合：%5</translation>
    </message>
    <message>
        <source>&lt;b&gt;Intention&lt;/b&gt;: %1</source>
        <translation>&lt;b&gt;意图&lt;/b&gt;：%1</translation>
    </message>
    <message>
        <source>unknown</source>
        <translation>未知</translation>
    </message>
    <message>
        <source>frame %1: %2 - %3</source>
        <translation>第 %1 帧：%2 - %3</translation>
    </message>
</context>
<context>
    <name>xtas::ProcessJob</name>
    <message>
        <source>%1 could not be started: %2</source>
        <translation>无法启动 %1：%2</translation>
    </message>
    <message>
        <source>%1 crashed%2</source>
        <translation>%1 崩溃%2</translation>
    </message>
    <message>
        <source>%1 exited with code %2</source>
        <translation>%1 已退出，退出码 %2</translation>
    </message>
    <message>
        <source>running</source>
        <translation>运行中</translation>
    </message>
    <message>
        <source>cancelling</source>
        <translation>正在取消</translation>
    </message>
</context>
<context>
    <name>xtas::ReviewPanel</name>
    <message>
        <source>pending</source>
        <translation>待处理</translation>
    </message>
    <message>
        <source>accepted</source>
        <translation>已接受</translation>
    </message>
    <message>
        <source>rejected</source>
        <translation>已拒绝</translation>
    </message>
    <message>
        <source>relabelled</source>
        <translation>已重新标注</translation>
    </message>
    <message>
        <source>Whole split</source>
        <translation>整个划分</translation>
    </message>
    <message>
        <source>Review queue</source>
        <translation>审核队列</translation>
    </message>
    <message>
        <source>Flagged segments</source>
        <translation>已标记片段</translation>
    </message>
    <message>
        <source>The VLM&apos;s raw answer appears here (Q asks it).</source>
        <translation>VLM 的原始回答显示在此处（按 Q 询问）。</translation>
    </message>
    <message>
        <source>set-safe (no ground truth needed)</source>
        <translation>set-safe（无需真值）</translation>
    </message>
    <message>
        <source>edit-safe (audit: needs ground truth)</source>
        <translation>edit-safe（审计：需要真值）</translation>
    </message>
    <message>
        <source>before</source>
        <translation>之前</translation>
    </message>
    <message>
        <source>flagged</source>
        <translation>已标记</translation>
    </message>
    <message>
        <source>after</source>
        <translation>之后</translation>
    </message>
    <message>
        <source>Accept (A)</source>
        <translation>接受 (A)</translation>
    </message>
    <message>
        <source>Reject (R)</source>
        <translation>拒绝 (R)</translation>
    </message>
    <message>
        <source>Relabel (E)</source>
        <translation>重新标注 (E)</translation>
    </message>
    <message>
        <source>Ask VLM (Q)</source>
        <translation>询问 VLM (Q)</translation>
    </message>
    <message>
        <source>Accept All...</source>
        <translation>全部接受...</translation>
    </message>
    <message>
        <source>Rule</source>
        <translation>规则</translation>
    </message>
    <message>
        <source>Accept</source>
        <translation>接受</translation>
    </message>
    <message>
        <source>Reject</source>
        <translation>拒绝</translation>
    </message>
    <message>
        <source>Relabel</source>
        <translation>重新标注</translation>
    </message>
    <message>
        <source>Ask VLM</source>
        <translation>询问 VLM</translation>
    </message>
    <message>
        <source>Next</source>
        <translation>下一个</translation>
    </message>
    <message>
        <source>Previous</source>
        <translation>上一个</translation>
    </message>
    <message>
        <source>%1  %2-%3  %4</source>
        <translation>%1  %2-%3  %4</translation>
    </message>
    <message>
        <source>  set %1</source>
        <translation>  集合 %1</translation>
    </message>
    <message>
        <source>  conf %1</source>
        <translation>  置信度 %1</translation>
    </message>
    <message>
        <source>  -&gt; %1</source>
        <translation>  -&gt; %1</translation>
    </message>
    <message>
        <source>%1 of %2 reviewed</source>
        <translation>已审核 %1/%2</translation>
    </message>
    <message>
        <source>No flagged segments: run inference (Model menu) or load predictions.</source>
        <translation>没有已标记的片段：请运行推理（模型菜单）或加载预测。</translation>
    </message>
    <message>
        <source>no video</source>
        <translation>无视频</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt;, frames %2-%3 (%4 frames)&lt;br&gt;predicted: &lt;b&gt;%5&lt;/b&gt;, mean confidence %6%7</source>
        <translation>&lt;b&gt;%1&lt;/b&gt;，帧 %2-%3（%4 帧）&lt;br&gt;预测：&lt;b&gt;%5&lt;/b&gt;，平均置信度 %6%7</translation>
    </message>
    <message>
        <source>, short</source>
        <translation>，过短</translation>
    </message>
    <message>
        <source>&lt;br&gt;conformal set (mean size %1): %2</source>
        <translation>&lt;br&gt;共形集（平均大小 %1）：%2</translation>
    </message>
    <message>
        <source>&lt;br&gt;VLM suggests: &lt;b&gt;%1&lt;/b&gt;%2</source>
        <translation>&lt;br&gt;VLM 建议：&lt;b&gt;%1&lt;/b&gt;%2</translation>
    </message>
    <message>
        <source> (kept by the acceptance rule)</source>
        <translation>（接受规则保留）</translation>
    </message>
    <message>
        <source>&lt;br&gt;VLM: no suggestion yet</source>
        <translation>&lt;br&gt;VLM：暂无建议</translation>
    </message>
    <message>
        <source>&lt;br&gt;decision: %1</source>
        <translation>&lt;br&gt;决定：%1</translation>
    </message>
    <message>
        <source>&lt;br&gt;ground truth now: &lt;b&gt;%1&lt;/b&gt;</source>
        <translation>&lt;br&gt;当前真值：&lt;b&gt;%1&lt;/b&gt;</translation>
    </message>
    <message>
        <source>&lt;br&gt;ground truth now: unlabelled</source>
        <translation>&lt;br&gt;当前真值：未标注</translation>
    </message>
    <message>
        <source>span edited</source>
        <translation>区间已修改</translation>
    </message>
    <message>
        <source>%1  %2-%3  mistake: %4  score %5</source>
        <translation>%1  %2-%3  错误：%4  得分 %5</translation>
    </message>
    <message>
        <source>confirmed</source>
        <translation>已确认</translation>
    </message>
    <message>
        <source>dismissed</source>
        <translation>已驳回</translation>
    </message>
    <message>
        <source>start</source>
        <translation>开始</translation>
    </message>
    <message>
        <source>raised</source>
        <translation>报出</translation>
    </message>
    <message>
        <source>end</source>
        <translation>结束</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt;, frames %2-%3: &lt;b&gt;%4&lt;/b&gt; (score %5), raised at frame %6&lt;br&gt;%7</source>
        <translation>&lt;b&gt;%1&lt;/b&gt;，第 %2-%3 帧：&lt;b&gt;%4&lt;/b&gt;（得分 %5），在第 %6 帧报出&lt;br&gt;%7</translation>
    </message>
    <message>
        <source>&lt;br&gt;step: %1%2</source>
        <translation>&lt;br&gt;步骤：%1%2</translation>
    </message>
    <message>
        <source> (with %1)</source>
        <translation>（与 %1）</translation>
    </message>
    <message>
        <source>&lt;br&gt;A confirms it into the annotation, R dismisses it, E edits its span.&lt;br&gt;decision: %1</source>
        <translation>&lt;br&gt;A 将其确认写入标注，R 驳回，E 修改其区间。&lt;br&gt;决定：%1</translation>
    </message>
    <message>
        <source>The model is not calibrated: it has no prediction sets to check suggestions against</source>
        <translation>模型未校准:没有可用于检查建议的预测集</translation>
    </message>
</context>
<context>
    <name>xtas::SegmentTrackModel</name>
    <message>
        <source>(unlabelled)</source>
        <translation>（未标注）</translation>
    </message>
    <message>
        <source>human</source>
        <translation>人工</translation>
    </message>
    <message>
        <source>model</source>
        <translation>模型</translation>
    </message>
    <message>
        <source>VLM</source>
        <translation>VLM</translation>
    </message>
    <message>
        <source>import</source>
        <translation>导入</translation>
    </message>
    <message>
        <source>Start</source>
        <translation>起点</translation>
    </message>
    <message>
        <source>Frames</source>
        <translation>帧数</translation>
    </message>
    <message>
        <source>Label</source>
        <translation>标签</translation>
    </message>
    <message>
        <source>Source</source>
        <translation>来源</translation>
    </message>
    <message>
        <source>Author</source>
        <translation>作者</translation>
    </message>
    <message>
        <source>Frames of this stream, counted from 0; the end is the first frame after the segment</source>
        <translation>此流的帧,从 0 开始计数;结束帧是该段之后的第一帧</translation>
    </message>
    <message>
        <source>End (excl.)</source>
        <translation>结束(不含)</translation>
    </message>
</context>
<context>
    <name>xtas::SettingsDialog</name>
    <message>
        <source>Settings</source>
        <translation>设置</translation>
    </message>
    <message>
        <source> s</source>
        <translation> 秒</translation>
    </message>
    <message>
        <source>all cores (%1)</source>
        <translation>全部核心（%1）</translation>
    </message>
    <message>
        <source>off</source>
        <translation>关闭</translation>
    </message>
    <message>
        <source>System default</source>
        <translation>系统默认</translation>
    </message>
    <message>
        <source>Vision-language model (OpenAI-compatible server)</source>
        <translation>视觉语言模型（OpenAI 兼容服务器）</translation>
    </message>
    <message>
        <source>Endpoint</source>
        <translation>端点</translation>
    </message>
    <message>
        <source>Model</source>
        <translation>模型</translation>
    </message>
    <message>
        <source>Max answer tokens</source>
        <translation>最大回答 token 数</translation>
    </message>
    <message>
        <source>Temperature</source>
        <translation>温度</translation>
    </message>
    <message>
        <source>Timeout</source>
        <translation>超时</translation>
    </message>
    <message>
        <source>API key: taken from XTAS_VLM_API_KEY (set).</source>
        <translation>API 密钥：取自 XTAS_VLM_API_KEY（已设置）。</translation>
    </message>
    <message>
        <source>API key: set XTAS_VLM_API_KEY in the environment if the server needs one; it is never stored.</source>
        <translation>API 密钥：如服务器需要，请在环境变量中设置 XTAS_VLM_API_KEY；密钥不会被保存。</translation>
    </message>
    <message>
        <source>General</source>
        <translation>常规</translation>
    </message>
    <message>
        <source>Torch threads</source>
        <translation>Torch 线程数</translation>
    </message>
    <message>
        <source>Autosave every</source>
        <translation>自动保存间隔</translation>
    </message>
    <message>
        <source>Language (after restart)</source>
        <translation>语言（重启后生效）</translation>
    </message>
    <message>
        <source>your name (no login name is set)</source>
        <translation>您的姓名(未设置登录名)</translation>
    </message>
    <message>
        <source>empty: the login name, %1</source>
        <translation>留空:使用登录名 %1</translation>
    </message>
    <message>
        <source>Recorded as the author of every segment you edit</source>
        <translation>记录为您编辑的每个片段的作者</translation>
    </message>
    <message>
        <source>Annotator</source>
        <translation>标注者</translation>
    </message>
</context>
<context>
    <name>xtas::StatusLine</name>
    <message>
        <source>Click for the earlier messages (View &gt; Messages)</source>
        <translation>点击查看之前的消息（视图 &gt; 消息）</translation>
    </message>
    <message>
        <source>Messages</source>
        <translation>消息</translation>
    </message>
</context>
<context>
    <name>xtas::ThreadJob</name>
    <message>
        <source>cancelling</source>
        <translation>正在取消</translation>
    </message>
</context>
<context>
    <name>xtas::TimelineWidget</name>
    <message>
        <source>Timeline</source>
        <translation>时间轴</translation>
    </message>
    <message>
        <source>frame %1</source>
        <translation>第 %1 帧</translation>
    </message>
    <message>
        <source>unlabelled</source>
        <translation>未标注</translation>
    </message>
    <message>
        <source>frames %1-%2 (%3 frames, %4 s)</source>
        <translation>帧 %1-%2（%3 帧，%4 秒）</translation>
    </message>
    <message>
        <source>%1 by %2</source>
        <translation>%1（%2）</translation>
    </message>
    <message>
        <source>%1 at frame %2: %3</source>
        <translation>%1，第 %2 帧：%3</translation>
    </message>
</context>
<context>
    <name>xtas::TrainJob</name>
    <message>
        <source>epoch %1/%2, loss %3, %4 left</source>
        <translation>轮次 %1/%2，损失 %3，剩余 %4</translation>
    </message>
    <message>
        <source>%1 min</source>
        <translation>%1 分钟</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 秒</translation>
    </message>
</context>
<context>
    <name>xtas::TrainingCurves</name>
    <message>
        <source>Training curves</source>
        <translation>训练曲线</translation>
    </message>
    <message>
        <source>Loss and accuracy appear here after the first epoch.</source>
        <translation>第一个轮次结束后，此处将显示损失和准确率。</translation>
    </message>
    <message>
        <source>epoch 1</source>
        <translation>轮次 1</translation>
    </message>
    <message>
        <source>epoch %1</source>
        <translation>轮次 %1</translation>
    </message>
    <message>
        <source>loss %1  train acc %2%</source>
        <translation>损失 %1  训练准确率 %2%</translation>
    </message>
    <message>
        <source>  val acc %1%</source>
        <translation>  验证准确率 %1%</translation>
    </message>
    <message>
        <source>loss</source>
        <translation>损失</translation>
    </message>
    <message>
        <source>val loss</source>
        <translation>验证损失</translation>
    </message>
    <message>
        <source>train acc</source>
        <translation>训练准确率</translation>
    </message>
    <message>
        <source>val acc</source>
        <translation>验证准确率</translation>
    </message>
</context>
<context>
    <name>xtas::VideoPanel</name>
    <message>
        <source>Synchronised views</source>
        <translation>同步视角</translation>
    </message>
    <message>
        <source>%1 has no video</source>
        <translation>%1 没有视频</translation>
    </message>
    <message>
        <source>%1 view</source>
        <translation>%1 视角</translation>
    </message>
    <message>
        <source>%1  frame %2</source>
        <translation>%1  第 %2 帧</translation>
    </message>
    <message>
        <source>no frame at this time (the %1 view covers demonstration frames %2-%3)</source>
        <translation>此时无帧（%1 视角覆盖演示帧 %2-%3）</translation>
    </message>
</context>
<context>
    <name>xtas::WorkbenchSession</name>
    <message>
        <source>skipped step</source>
        <translation>跳过的步骤</translation>
    </message>
    <message>
        <source>repeated</source>
        <translation>重复</translation>
    </message>
    <message>
        <source>out of order</source>
        <translation>顺序错误</translation>
    </message>
    <message>
        <source>unusual duration</source>
        <translation>异常时长</translation>
    </message>
    <message>
        <source>unexpected</source>
        <translation>意外动作</translation>
    </message>
    <message>
        <source>%1 is not a model bundle (no model.json)</source>
        <translation>%1 不是模型包（缺少 model.json）</translation>
    </message>
    <message>
        <source>The prediction of %1 is shown but not kept: %2</source>
        <translation>%1 的预测已显示但未保存：%2</translation>
    </message>
    <message>
        <source>%1: no predictions for any stream of this dataset (expected &lt;stream&gt;.txt or &lt;stream&gt;.logits.npy)</source>
        <translation>%1：此数据集的所有流均无预测（应为 &lt;stream&gt;.txt 或 &lt;stream&gt;.logits.npy）</translation>
    </message>
    <message>
        <source>There is no review item %1 (the queue has %2)</source>
        <translation>没有审核项 %1（队列中有 %2 项）</translation>
    </message>
    <message>
        <source>No VLM suggestion for this segment: Q asks the VLM, E relabels by hand.</source>
        <translation>此片段没有 VLM 建议：按 Q 询问 VLM，按 E 手动重新标注。</translation>
    </message>
    <message>
        <source>Accept VLM suggestion %1 for frames %2-%3</source>
        <translation>接受帧 %2-%3 的 VLM 建议 %1</translation>
    </message>
    <message>
        <source>Reject the suggestion for frames %1-%2</source>
        <translation>拒绝帧 %1-%2 的建议</translation>
    </message>
    <message>
        <source>There is no class %1 (the vocabulary has %2)</source>
        <translation>不存在类别 %1（词表共 %2 个类别）</translation>
    </message>
    <message>
        <source>Relabel frames %1-%2 as %3</source>
        <translation>将帧 %1-%2 重新标注为 %3</translation>
    </message>
    <message>
        <source>Review item %1 is not a mistake</source>
        <translation>审核项 %1 不是错误</translation>
    </message>
    <message>
        <source>This mistake is confirmed already (Undo takes it back).</source>
        <translation>此错误已确认（撤销可取消确认）。</translation>
    </message>
    <message>
        <source>Confirm %1 at frames %2-%3</source>
        <translation>确认第 %2-%3 帧的%1</translation>
    </message>
    <message>
        <source>Dismiss %1 at frames %2-%3</source>
        <translation>驳回第 %2-%3 帧的%1</translation>
    </message>
    <message>
        <source>%1: %2 of %3 kept, Edit of the prediction %4 -&gt; %5</source>
        <translation>%1：保留 %2/%3，预测的 Edit %4 -&gt; %5</translation>
    </message>
    <message>
        <source>%1: %2 of %3 kept (no ground truth: Edit unknown)</source>
        <translation>%1：保留 %2/%3（无真值：Edit 未知）</translation>
    </message>
    <message>
        <source>edit-safe needs ground truth; skipped: %1</source>
        <translation>edit-safe 需要真值；已跳过：%1</translation>
    </message>
    <message>
        <source>The review queue changed (%1 is gone): nothing was written; plan Accept All again</source>
        <translation>审核队列已更改（%1 已不存在）：未写入任何内容；请重新执行全部接受</translation>
    </message>
    <message>
        <source>Nothing was written: %1</source>
        <translation>未写入任何内容：%1</translation>
    </message>
    <message>
        <source>Nothing was written: %1 frames %2-%3: %4</source>
        <translation>未写入任何内容：%1 帧 %2-%3：%4</translation>
    </message>
    <message numerus="yes">
        <source>Accept %n VLM suggestion(s) (%1)</source>
        <translation>
            <numerusform>接受 %n 条 VLM 建议（%1）</numerusform>
        </translation>
    </message>
    <message>
        <source>The predictions are shown but not kept: %1</source>
        <translation>预测已显示但未保存：%1</translation>
    </message>
    <message>
        <source>%1 (its streams are shown with temperature 1)</source>
        <translation>%1（其中的流以温度 1 显示）</translation>
    </message>
</context>
</TS>
